ns_add_layer(store DEPS needlesteer::io SQLite::SQLite3 Threads::Threads)
# schema/results.sql is compiled into the library (generated/needlesteer/results_schema.hpp),
# so the binary needs no data files; editing the .sql file re-runs the configure step.
set(_schema "${PROJECT_SOURCE_DIR}/schema/results.sql")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_schema}")
file(READ "${_schema}" NEEDLESTEER_SCHEMA_SQL)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/results_schema.hpp.in"
               "${PROJECT_BINARY_DIR}/generated/needlesteer/results_schema.hpp" @ONLY)
