# Benchmarks (Google Benchmark): bench/*_bench.cpp, one executable each. Not run by ctest.
add_library(needlesteer_bench_deps INTERFACE)
foreach(layer core mesh fem sim robot scene control store study)
  if(TARGET ns_${layer})
    target_link_libraries(needlesteer_bench_deps INTERFACE needlesteer::${layer})
  endif()
endforeach()
target_link_libraries(needlesteer_bench_deps INTERFACE needlesteer::nn)  # nn_forward_bench
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(_b ${_benches})
  get_filename_component(_name ${_b} NAME_WE)
  add_executable(${_name} ${_b})
  target_link_libraries(${_name} PRIVATE benchmark::benchmark needlesteer_bench_deps)
  target_compile_definitions(${_name} PRIVATE NS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(training_bench PRIVATE needlesteer::learn)  # the one bench with libtorch
