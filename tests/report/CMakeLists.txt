ns_add_tests(report DEPS needlesteer::report SQLite::SQLite3)
