ns_add_layer(scene DEPS needlesteer::sim)
