ns_add_tests(control DEPS needlesteer::control)
