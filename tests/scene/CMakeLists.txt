ns_add_tests(scene DEPS needlesteer::scene)
