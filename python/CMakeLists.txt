# The Python module `needlesteer` (docs/python.md): a pybind11 extension one layer above the C++
# libraries it exposes (study, control, store, and the torch-free part of learn: the dataset
# loader, split and scalers), plus the pure-Python package around it (needlesteer/: the
# Gymnasium-style environment). It never links libtorch.
#   build tree:  PYTHONPATH=<build>/python python3 -c 'import needlesteer'
#   install:     cmake --install <build>  ->  <prefix>/${NEEDLESTEER_PYTHON_INSTALL_DIR}/needlesteer
# Debian's python3 is the one the packages (python3-dev, python3-numpy, python3-pytest) serve; a
# python3 found earlier on PATH (pyenv, a venv) may lack them: prefer /usr/bin/python3 unless
# Python3_EXECUTABLE is given.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The python3 the module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)  # Debian pybind11-dev

# The learn layer's library links libtorch; its training-file reader, dataset loader and split are
# torch-free translation units, compiled here as they are (the code `needlesteer train` runs).
set(_learn_data "${PROJECT_SOURCE_DIR}/src/learn/training_loader.cpp" "${PROJECT_SOURCE_DIR}/src/learn/dataset.cpp"
                "${PROJECT_SOURCE_DIR}/src/learn/split.cpp")

pybind11_add_module(needlesteer_python MODULE NO_EXTRAS
  src/module.cpp src/data.cpp src/render.cpp ${_learn_data})
set_target_properties(needlesteer_python PROPERTIES
  OUTPUT_NAME _needlesteer
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/needlesteer")
target_include_directories(needlesteer_python PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_definitions(needlesteer_python PRIVATE NEEDLESTEER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The layers' symbols stay inside the module (-Wl,--exclude-libs): only PyInit__needlesteer is exported.
target_link_libraries(needlesteer_python PRIVATE needlesteer::study OpenCV::imgproc OpenCV::core)
target_link_options(needlesteer_python PRIVATE -Wl,--exclude-libs,ALL)

# The pure-Python files beside the extension (copied at build time, so an edit needs a build).
set(_py_files __init__.py gym.py spaces.py policy.py)
set(_py_out)
foreach(f ${_py_files})
  add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/needlesteer/${f}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/needlesteer/${f}"
            "${CMAKE_CURRENT_BINARY_DIR}/needlesteer/${f}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/needlesteer/${f}")
  list(APPEND _py_out "${CMAKE_CURRENT_BINARY_DIR}/needlesteer/${f}")
endforeach()
add_custom_target(needlesteer_python_files ALL DEPENDS ${_py_out})
add_dependencies(needlesteer_python needlesteer_python_files)

set(NEEDLESTEER_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the needlesteer package, relative to the prefix")
install(TARGETS needlesteer_python LIBRARY DESTINATION "${NEEDLESTEER_PYTHON_INSTALL_DIR}/needlesteer")
install(FILES ${_py_out} DESTINATION "${NEEDLESTEER_PYTHON_INSTALL_DIR}/needlesteer")

# pytest tests (tests/python, ctest label "python"): one ctest per file, so ctest -j runs them
# side by side. They compare with the CLI's stored trials, so they need the needlesteer program.
if(NEEDLESTEER_BUILD_TESTS AND TARGET needlesteer)
  file(GLOB _py_tests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/python/test_*.py")
  set(_py_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PYTHONDONTWRITEBYTECODE=1"
      "NEEDLESTEER_CLI=$<TARGET_FILE:needlesteer>" "NEEDLESTEER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "NEEDLESTEER_BINARY_DIR=${PROJECT_BINARY_DIR}" "NEEDLESTEER_CMAKE=${CMAKE_COMMAND}")
  foreach(t ${_py_tests})
    get_filename_component(_name "${t}" NAME_WE)
    string(REGEX REPLACE "^test_" "" _name "${_name}")
    add_test(NAME python.${_name}
             COMMAND Python3::Interpreter -m pytest -q -p no:cacheprovider "${t}"
             WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set_tests_properties(python.${_name} PROPERTIES LABELS "python" TIMEOUT 300 ENVIRONMENT "${_py_env}")
  endforeach()
endif()
