ns_add_layer(nn DEPS needlesteer::io)
