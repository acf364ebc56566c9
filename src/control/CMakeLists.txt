ns_add_layer(control DEPS needlesteer::scene needlesteer::robot needlesteer::nn)
