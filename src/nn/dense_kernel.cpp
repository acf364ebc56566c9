#include "nn/dense_kernel.hpp"
#include "core/layers.hpp"

#include <Eigen/Core>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define NS_NN_HAVE_AVX2_KERNEL 1
#include <immintrin.h>
#endif

namespace needlesteer::nn::detail {

void dense_generic(const float* w, int rows, int ld, const float* x, const float* b, const float* r, float* y,
                   bool relu, bool /*reverse*/) {
  using RowMajorXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<Eigen::VectorXf> ym(y, rows);
  const auto product = Eigen::Map<const RowMajorXf>(w, rows, ld) * Eigen::Map<const Eigen::VectorXf>(x, ld);
  if (r == y) {  // the residual is y itself: accumulate onto it
    ym.noalias() += product;
  } else {
    ym.noalias() = product;
    if (r) ym += Eigen::Map<const Eigen::VectorXf>(r, rows);
  }
  ym += Eigen::Map<const Eigen::VectorXf>(b, rows);
  if (relu) ym = ym.cwiseMax(0.0f);
}

#ifdef NS_NN_HAVE_AVX2_KERNEL
namespace {

// Eight rows at once: eight independent FMA chains share each load of x.
__attribute__((target("avx2,fma"))) void block8(const float* w, int ld, const float* x, const float* b, const float* r,
                                                float* y, bool relu) {
  __m256 a[kRowBlock];
  for (int i = 0; i < kRowBlock; ++i) a[i] = _mm256_setzero_ps();
  for (int c = 0; c < ld; c += kColBlock) {
    const __m256 xv = _mm256_loadu_ps(x + c);
    for (int i = 0; i < kRowBlock; ++i)
      a[i] = _mm256_fmadd_ps(_mm256_loadu_ps(w + static_cast<long>(i) * ld + c), xv, a[i]);
  }
  for (int i0 = 0; i0 < kRowBlock; i0 += 4) {  // four horizontal sums per pass
    const __m256 s = _mm256_hadd_ps(_mm256_hadd_ps(a[i0], a[i0 + 1]), _mm256_hadd_ps(a[i0 + 2], a[i0 + 3]));
    __m128 q = _mm_add_ps(_mm256_castps256_ps128(s), _mm256_extractf128_ps(s, 1));
    q = _mm_add_ps(q, _mm_loadu_ps(b + i0));
    if (r) q = _mm_add_ps(q, _mm_loadu_ps(r + i0));
    if (relu) q = _mm_max_ps(q, _mm_setzero_ps());
    _mm_storeu_ps(y + i0, q);
  }
}

void dense_avx2_impl(const float* w, int rows, int ld, const float* x, const float* b, const float* r, float* y,
                     bool relu, bool reverse) {
  const int blocks = rows / kRowBlock;
  for (int k = 0; k < blocks; ++k) {
    const long row = static_cast<long>(reverse ? blocks - 1 - k : k) * kRowBlock;
    block8(w + row * ld, ld, x, b + row, r ? r + row : nullptr, y + row, relu);
  }
}

}  // namespace

DenseKernel dense_avx2() {
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok ? &dense_avx2_impl : nullptr;
}
#else
DenseKernel dense_avx2() { return nullptr; }
#endif

DenseKernel best_dense_kernel() {
  if (const DenseKernel k = dense_avx2()) return k;
  return &dense_generic;
}

}  // namespace needlesteer::nn::detail
