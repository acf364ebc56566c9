cmake_minimum_required(VERSION 3.25)
project(needlesteer VERSION 0.1.0 DESCRIPTION "Robotic flexible-needle steering simulator" LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
option(NEEDLESTEER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NEEDLESTEER_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(NEEDLESTEER_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(NEEDLESTEER_FUZZ "Build the libFuzzer target of the input readers (clang; tests/fuzz)" OFF)
option(NEEDLESTEER_BUILD_PYTHON "Build the Python module `needlesteer` (python/, pybind11) and its tests" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Dependencies, one namespaced target each (Debian 12 packages; see cmake/setup.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # Eigen3::Eigen
find_package(CHOLMOD REQUIRED)                       # CHOLMOD::CHOLMOD   (cmake/FindCHOLMOD.cmake)
find_package(yaml-cpp REQUIRED)                      # yaml-cpp::yaml-cpp (aliased below)
find_package(TBB REQUIRED)                           # TBB::tbb
find_package(SQLite3 REQUIRED)                       # SQLite::SQLite3
find_package(CLI11 REQUIRED)                         # CLI11::CLI11
find_package(OpenCVModules REQUIRED)                 # OpenCV::core/imgproc/imgcodecs
find_package(Gmsh REQUIRED)                          # Gmsh::Gmsh
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)               # nlohmann_json::nlohmann_json
if(TARGET yaml-cpp AND NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp INTERFACE IMPORTED)
  target_link_libraries(yaml-cpp::yaml-cpp INTERFACE yaml-cpp)
endif()
find_package(Torch REQUIRED)                         # Torch::Torch       (cmake/FindTorch.cmake)

# Warnings and sanitizers for our own code only.
add_library(needlesteer_options INTERFACE)
target_compile_features(needlesteer_options INTERFACE cxx_std_20)
target_compile_options(needlesteer_options INTERFACE -Wall -Wextra -Wpedantic)
if(NEEDLESTEER_SANITIZE)
  target_compile_options(needlesteer_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(needlesteer_options INTERFACE -fsanitize=address,undefined)
endif()
# The Python module links the layers' static libraries into one shared object: they are compiled
# position-independent for it, without semantic interposition (the code inlines as in the CLI).
# Not under the sanitizers: an ASan-instrumented module loads only into a python that has the ASan
# runtime preloaded (LD_PRELOAD), which the pytest tests would need set up by hand; the C++ suite
# under ASan covers the code the module calls.
if(NEEDLESTEER_BUILD_PYTHON AND (NEEDLESTEER_SANITIZE OR NEEDLESTEER_FUZZ))
  message(STATUS "needlesteer: the Python module is not built with the sanitizers (see CMakeLists.txt)")
  set(NEEDLESTEER_BUILD_PYTHON OFF)
endif()
if(NEEDLESTEER_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  target_compile_options(needlesteer_options INTERFACE -fno-semantic-interposition)
endif()
if(NEEDLESTEER_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "NEEDLESTEER_FUZZ needs clang (libFuzzer): configure with the fuzz preset "
                      "(CMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()

# Version and git revision, baked in at configure time.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
                OUTPUT_VARIABLE NEEDLESTEER_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR NEEDLESTEER_GIT_REVISION STREQUAL "")
  set(NEEDLESTEER_GIT_REVISION "unknown")
endif()
configure_file(src/core/version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/needlesteer/version.hpp" @ONLY)
# Re-configure when HEAD moves, so a build after a commit stores the revision it was built from.
foreach(_git_file HEAD packed-refs)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git/${_git_file}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/.git/${_git_file}")
  endif()
endforeach()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git/HEAD")
  file(READ "${CMAKE_CURRENT_SOURCE_DIR}/.git/HEAD" _git_head)
  if(_git_head MATCHES "^ref: ([^\n]+)")
    string(STRIP "${CMAKE_MATCH_1}" _git_ref)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git/${_git_ref}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/.git/${_git_ref}")
    endif()
  endif()
endif()

# Precompiled headers: Eigen and the standard headers most files include cost about 1.4 s of
# parsing per file (2 s with GoogleTest), over half of a small file's compile; compiled once per
# kind of target (the layers' libraries, the test executables, the CLI) they are loaded instead
# (the test command's 12 minutes). Off: every file parses its own includes, as without them.
option(NEEDLESTEER_PCH "Precompile Eigen and the common standard headers" ON)
if(NEEDLESTEER_PCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 does not suppress its middle-end warnings in system headers that come through a
  # precompiled header, and libstdc++'s std::string inlines into its known memcpy false positives
  # (-Warray-bounds, -Wrestrict, -Wstringop-overflow, -Wstringop-overread) in files that build
  # strings. With NEEDLESTEER_PCH=OFF they stay on.
  target_compile_options(needlesteer_options INTERFACE -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow
                                                       -Wno-stringop-overread)
endif()
set(NEEDLESTEER_PCH_HEADERS <Eigen/Core> <algorithm> <cmath> <filesystem> <functional> <map> <memory>
                            <optional> <string> <string_view> <vector>)
# ns_precompile(<target> <reuse-from or "">): gives the target the precompiled headers, its own
# (extra headers after the first two arguments) or those of another target with the same flags.
function(ns_precompile target reuse_from)
  if(NOT NEEDLESTEER_PCH)
    return()
  endif()
  if(reuse_from)
    target_precompile_headers(${target} REUSE_FROM ${reuse_from})
  else()
    target_precompile_headers(${target} PRIVATE ${NEEDLESTEER_PCH_HEADERS} ${ARGN})
  endif()
endfunction()

# ns_add_layer(<layer> DEPS <targets...>): one static library per folder of src/, named
# needlesteer::<layer>; includes are rooted at src/ ("fem/tet_fem.hpp").
function(ns_add_layer layer)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  if(_sources)
    add_library(ns_${layer} STATIC ${_sources})
    set(_scope PUBLIC)
    if(layer STREQUAL "core")
      ns_precompile(ns_core "")
    else()
      ns_precompile(ns_${layer} ns_core)  # the same flags as core's: one precompiled header for all
    endif()
  else()  # header-only so far
    add_library(ns_${layer} INTERFACE)
    set(_scope INTERFACE)
  endif()
  add_library(needlesteer::${layer} ALIAS ns_${layer})
  target_include_directories(ns_${layer} ${_scope} "${PROJECT_SOURCE_DIR}/src" "${PROJECT_BINARY_DIR}/generated")
  target_link_libraries(ns_${layer} ${_scope} needlesteer_options ${ARG_DEPS})
endfunction()

# Layers, bottom to top (a layer may only use the ones above it in this list).
foreach(layer core io mesh fem sim robot scene nn control store study learn report cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/CMakeLists.txt")
    add_subdirectory(src/${layer})
  endif()
endforeach()

if(NEEDLESTEER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
elseif(NEEDLESTEER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(NEEDLESTEER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(NEEDLESTEER_BUILD_PYTHON)
  add_subdirectory(python)  # after the tests: its pytest tests (tests/python) register with ctest
endif()
