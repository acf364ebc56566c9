ns_add_layer(io DEPS needlesteer::core yaml-cpp::yaml-cpp nlohmann_json::nlohmann_json)
