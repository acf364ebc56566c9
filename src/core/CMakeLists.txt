ns_add_layer(core DEPS Eigen3::Eigen)
