#include "study/runner_math_threads.hpp"
#include "core/layers.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <initializer_list>

namespace needlesteer::study {
namespace {
// Looked up at run time: the libraries are optional dependencies of the solvers below us.
void call_if_loaded(const char* symbol, int n) {
  using Fn = void (*)(int);
  if (void* p = dlsym(RTLD_DEFAULT, symbol)) reinterpret_cast<Fn>(p)(n);
}
}  // namespace

void pin_math_library_threads() {
  for (const char* var : {"OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"})
    setenv(var, "1", /*overwrite=*/1);
  call_if_loaded("openblas_set_num_threads", 1);
  call_if_loaded("omp_set_num_threads", 1);
}

void pin_math_threads_in_this_thread() {
  thread_local bool pinned = false;
  if (pinned) return;
  pinned = true;
  call_if_loaded("omp_set_num_threads", 1);
}

}  // namespace needlesteer::study
