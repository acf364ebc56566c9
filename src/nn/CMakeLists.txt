ns_add_layer(nn DEPS needlesteer::core nlohmann_json::nlohmann_json)
