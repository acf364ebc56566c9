ns_add_tests(fem DEPS needlesteer::fem)
