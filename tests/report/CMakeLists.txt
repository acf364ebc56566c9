ns_add_tests(report DEPS needlesteer::report needlesteer::study SQLite::SQLite3)
