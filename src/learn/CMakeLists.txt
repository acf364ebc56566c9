ns_add_layer(learn DEPS needlesteer::study needlesteer::nn Torch::Torch)
