ns_add_layer(sim DEPS needlesteer::fem)
