ns_add_layer(nn DEPS needlesteer::core yaml-cpp::yaml-cpp)
