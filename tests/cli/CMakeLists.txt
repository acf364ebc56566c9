# End-to-end tests of the needlesteer executable (run as a subprocess).
ns_add_tests(cli DEPS needlesteer::study OpenCV::imgcodecs)
if(TARGET cli_tests)  # the CLI end-to-end tests run the real executable
  add_dependencies(cli_tests needlesteer)
  target_compile_definitions(cli_tests PRIVATE NEEDLESTEER_EXE="$<TARGET_FILE:needlesteer>")
endif()
