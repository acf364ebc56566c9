// InverseModel::predict and forward_scaled allocate nothing after construction (a controller
// calls them every step, in every trial thread). Counted by interposing malloc, which Eigen and
// operator new both end in; not under a sanitizer, which owns malloc itself.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "nn/mlp.hpp"
#include "nn_test_models.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define NS_NN_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define NS_NN_COUNT_MALLOC 0
#endif
#endif
#if !defined(NS_NN_COUNT_MALLOC) && defined(__GLIBC__)
#define NS_NN_COUNT_MALLOC 1
#endif

#if NS_NN_COUNT_MALLOC
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
}  // namespace

extern "C" void* __libc_malloc(std::size_t size) noexcept;
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace needlesteer::nn {
namespace {

#if NS_NN_COUNT_MALLOC
template <class F>
long mallocs_in(F&& f) {
  g_mallocs = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_mallocs;
}

TEST(NnInverseModel, ForwardAllocatesNothing) {
  // The probe works: operator new and an Eigen vector do reach the counted malloc (through
  // volatile pointers, so the compiler cannot elide the allocations).
  ASSERT_GT(mallocs_in([] {
              int* volatile p = new int[100];
              delete[] p;
            }),
            0)
      << "malloc is not interposed here";
  ASSERT_GT(mallocs_in([] {
              Eigen::VectorXf* volatile v = new Eigen::VectorXf(1000);
              delete v;
            }),
            1);
  for (const Architecture& arch : {testing::fcn({24, 16}), testing::rfcn(16, 3)}) {
    const ModelFile m = testing::random_model(arch, 1);
    InverseModel net(m);
    Eigen::Matrix<double, 14, 1> x = Eigen::Matrix<double, 14, 1>::Constant(0.25);
    Eigen::VectorXf z = Eigen::VectorXf::Constant(14, 0.5f);
    double sink = 0.0;
    EXPECT_EQ(mallocs_in([&] {
                for (int i = 0; i < 10; ++i) {
                  sink += net.predict(x)[0];
                  sink += net.forward_scaled(z)[0];
                }
              }),
              0)
        << network_kind_name(arch.kind);
    EXPECT_TRUE(std::isfinite(sink));
  }
}
#else
TEST(NnInverseModel, ForwardAllocatesNothing) { GTEST_SKIP() << "malloc cannot be counted in this build"; }
#endif

}  // namespace
}  // namespace needlesteer::nn
