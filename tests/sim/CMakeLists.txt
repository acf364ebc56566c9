ns_add_tests(sim DEPS needlesteer::sim)
