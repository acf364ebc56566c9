ns_add_tests(robot DEPS needlesteer::robot)
