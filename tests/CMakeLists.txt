# ns_add_tests(<layer> DEPS <targets...>): tests/<layer>/*_test.cpp -> <layer>_tests and
# tests/<layer>/*_verification_test.cpp -> <layer>_verification_tests (analytic references,
# ctest label "verification": `ctest --preset release -L verification`).
# The flags of every test file; ns_test_pch holds the test files' precompiled headers (GoogleTest
# on top of the layers' set), built once with these flags and reused by every test executable.
function(ns_test_flags name)
  target_link_libraries(${name} PRIVATE needlesteer::core GTest::gtest GTest::gmock)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  # The test files themselves at -O1 in Release: they are assertions around the -O3 libraries they
  # test, and -O1 compiles them about a quarter faster (the test command's 12 minutes). Without
  # -ffast-math the optimization level changes no floating-point result.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_compile_definitions(${name} PRIVATE
    NEEDLESTEER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NEEDLESTEER_BINARY_DIR="${PROJECT_BINARY_DIR}")
endfunction()
# An executable (no tests), so that it is compiled position-independent as an executable (-fPIE)
# like the ones that reuse its header (an object library's -fPIC would not match).
add_executable(ns_test_pch "${CMAKE_CURRENT_SOURCE_DIR}/pch_holder.cpp")
target_link_libraries(ns_test_pch PRIVATE GTest::gtest_main)
ns_test_flags(ns_test_pch)
ns_precompile(ns_test_pch "" <gmock/gmock.h> <gtest/gtest.h>)

function(ns_add_test_exe name labels deps)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${deps} GTest::gtest_main GTest::gmock)
  ns_test_flags(${name})
  ns_precompile(${name} ns_test_pch)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

function(ns_add_tests layer)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _all CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
  file(GLOB _verification CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_verification_test.cpp")
  set(_unit ${_all})
  if(_verification)
    list(REMOVE_ITEM _unit ${_verification})
    # One label only: gtest_discover_tests flattens a list-valued LABELS property.
    ns_add_test_exe(${layer}_verification_tests "verification" "${ARG_DEPS}" ${_verification})
  endif()
  if(_unit)
    ns_add_test_exe(${layer}_tests "${layer}" "${ARG_DEPS}" ${_unit})
  endif()
endfunction()

foreach(layer core io mesh fem sim robot scene nn control store study learn report cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt")
    add_subdirectory(${layer})
  endif()
endforeach()

# The fuzzing regression corpus (replayed by learn_tests) and the SLURM cluster test.
add_subdirectory(fuzz)
add_subdirectory(cluster)

# Every relative Markdown link and every docs/... path cited in code resolves, and nothing refers
# to a file outside the repository (ctest label "docs"; Python 3, which libtorch-dev pulls in).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.links COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py"
                                   "${PROJECT_SOURCE_DIR}")
  set_tests_properties(docs.links PROPERTIES LABELS "docs")
else()
  message(WARNING "python3 not found: the docs link test (tests/docs/check_links.py) is not registered")
endif()

# The C++ sources are formatted as .clang-format says (ctest label "format"; clang-format 14).
add_test(NAME format.check COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(format.check PROPERTIES LABELS "format")
