ns_add_layer(fem DEPS needlesteer::mesh CHOLMOD::CHOLMOD)
