ns_add_tests(io DEPS needlesteer::io)
