ns_add_tests(store DEPS needlesteer::store)
