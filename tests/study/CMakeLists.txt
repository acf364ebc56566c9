ns_add_tests(study DEPS needlesteer::study)
