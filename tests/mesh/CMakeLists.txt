ns_add_tests(mesh DEPS needlesteer::mesh)
