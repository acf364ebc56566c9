ns_add_layer(robot DEPS needlesteer::core)
