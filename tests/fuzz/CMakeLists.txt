# Fuzzing the input readers (study, training file, --set): tests/fuzz/input_fuzz_target.cpp.
if(NEEDLESTEER_FUZZ)
  # clang's libFuzzer (-DNEEDLESTEER_FUZZ=ON, the `fuzz` preset): build/fuzz/tests/fuzz/input_fuzz.
  # Only the sources the two readers use are built, with coverage, ASan and UBSan (a UB report
  # aborts: it is a finding): not the whole tree, and not libtorch. A link error here means a
  # reader uses a new file: add it to this list.
  set(_src "${PROJECT_SOURCE_DIR}/src")
  add_executable(input_fuzz input_fuzz_target.cpp
    ${_src}/study/study_loader.cpp ${_src}/study/study_chain.cpp ${_src}/study/variant_sweep.cpp
    ${_src}/study/cross_checks.cpp ${_src}/study/overrides.cpp
    ${_src}/learn/training_loader.cpp ${_src}/nn/model_file.cpp ${_src}/nn/input_layout.cpp
    ${_src}/io/file.cpp ${_src}/io/hash.cpp ${_src}/io/json.cpp ${_src}/io/key_suggestion.cpp
    ${_src}/io/value_text.cpp ${_src}/io/yaml_file.cpp ${_src}/io/yaml_reader.cpp ${_src}/io/yaml_writer.cpp
    ${_src}/core/units.cpp ${_src}/core/quoted_text.cpp)
  target_include_directories(input_fuzz PRIVATE "${_src}" "${PROJECT_BINARY_DIR}/generated")
  target_link_libraries(input_fuzz PRIVATE Eigen3::Eigen yaml-cpp::yaml-cpp nlohmann_json::nlohmann_json)
  target_compile_features(input_fuzz PRIVATE cxx_std_20)
  target_compile_options(input_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)
  target_link_options(input_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
if(TARGET learn_tests)
  # The regression corpus in the normal suite: learn_tests links both readers already (no new
  # executable); corpus_replay_test.cpp feeds each file of corpus/ to the same function.
  target_sources(learn_tests PRIVATE corpus_replay_test.cpp input_fuzz_target.cpp)
endif()
