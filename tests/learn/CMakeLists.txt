ns_add_tests(learn DEPS needlesteer::learn)
if(TARGET learn_tests AND TARGET needlesteer)  # cli_train_test runs the real executable
  add_dependencies(learn_tests needlesteer)
  target_compile_definitions(learn_tests PRIVATE NEEDLESTEER_EXE="$<TARGET_FILE:needlesteer>")
endif()
