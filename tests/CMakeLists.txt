# ns_add_tests(<layer> DEPS <targets...>): tests/<layer>/*_test.cpp -> <layer>_tests, discovered by ctest.
# Verification cases (analytic references) carry the ctest label "verification".
function(ns_add_tests layer)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
  if(NOT _sources)
    return()
  endif()
  add_executable(${layer}_tests ${_sources})
  target_link_libraries(${layer}_tests PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  target_include_directories(${layer}_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${layer}_tests PRIVATE
    NEEDLESTEER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NEEDLESTEER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${layer}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${layer}")
endfunction()

foreach(layer core mesh fem sim robot scene control store study report cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt")
    add_subdirectory(${layer})
  endif()
endforeach()
