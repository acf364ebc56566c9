ns_add_tests(core DEPS needlesteer::core)
