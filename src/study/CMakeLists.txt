ns_add_layer(study DEPS needlesteer::control needlesteer::store yaml-cpp::yaml-cpp TBB::tbb)
