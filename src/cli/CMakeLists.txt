# The executable: src/cli/*.cpp (one file per subcommand) -> needlesteer.
file(GLOB _cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(needlesteer ${_cli_sources})
target_link_libraries(needlesteer PRIVATE needlesteer_options needlesteer::study needlesteer::learn needlesteer::report CLI11::CLI11)
target_include_directories(needlesteer PRIVATE "${PROJECT_SOURCE_DIR}/src")
ns_precompile(needlesteer "" <CLI/CLI.hpp>)  # every subcommand's file parses CLI11 (about 2 s)
# The CLI lands next to the build root, e.g. build/release/needlesteer.
set_target_properties(needlesteer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
