#pragma once
#include "core/layers.hpp"
// Keeps BLAS/OpenMP single-threaded inside trial workers: trials are the parallelism, and a
// multi-threaded BLAS inside parallel trials oversubscribes the cores and slows CHOLMOD
// (numbers: docs/performance.md).
namespace needlesteer::study {

/// Sets OMP/OPENBLAS/MKL_NUM_THREADS=1 (for libraries that read them later) and, when the
/// process has OpenBLAS loaded, calls openblas_set_num_threads(1). Call early in main.
void pin_math_library_threads();
/// Per worker thread: omp_set_num_threads(1) when OpenMP is loaded (its setting is per thread).
void pin_math_threads_in_this_thread();

}  // namespace needlesteer::study
