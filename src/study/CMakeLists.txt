ns_add_layer(study DEPS needlesteer::control needlesteer::store yaml-cpp::yaml-cpp TBB::tbb)
# studies/convergence_gel.yaml is compiled into the library
# (generated/needlesteer/convergence_study_text.hpp), so that `needlesteer verify --only
# convergence` runs exactly that file without the source tree; editing it re-runs the configure step.
set(_convergence "${PROJECT_SOURCE_DIR}/studies/convergence_gel.yaml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_convergence}")
file(READ "${_convergence}" NEEDLESTEER_CONVERGENCE_STUDY_YAML)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/convergence_study_text.hpp.in"
               "${PROJECT_BINARY_DIR}/generated/needlesteer/convergence_study_text.hpp" @ONLY)
