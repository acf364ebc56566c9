ns_add_tests(nn DEPS needlesteer::nn)
