#pragma once
#include "core/layers.hpp"
// The inner loop of the forward pass: one fully connected layer at batch 1, on zero-padded
// row-major float32 storage. The project builds for baseline x86-64 (SSE2); an AVX2 + FMA kernel
// chosen at run time runs the FCN near the cache bandwidth its weights allow, well ahead of
// Eigen's SSE2 product (bench/nn_forward_bench.cpp; numbers: docs/results/2026-12-15-benchmarks.md).
// It is a target attribute, not a -march flag, so no Eigen code is compiled twice for two
// instruction sets (ODR).
namespace needlesteer::nn::detail {

inline constexpr int kRowBlock = 8;  // rows are padded to a multiple of this (one kernel block)
inline constexpr int kColBlock = 8;  // so are columns (one AVX2 register of floats)

/// y = relu?(W x + b [+ r]) with W rows x ld row-major; x: ld; b, y and r (optional): rows.
/// rows % kRowBlock == 0, ld % kColBlock == 0. r may be y itself; x may not alias y.
/// `reverse` walks the row blocks last to first: the same numbers bit for bit, but alternating
/// it between calls reuses the rows still in cache (the 512-wide FCN is just over a 2 MB L2).
using DenseKernel = void (*)(const float* w, int rows, int ld, const float* x, const float* b, const float* r, float* y,
                             bool relu, bool reverse);

/// Eigen's product; works everywhere (ignores `reverse`).
void dense_generic(const float* w, int rows, int ld, const float* x, const float* b, const float* r, float* y,
                   bool relu, bool reverse);
/// The AVX2 + FMA kernel, or nullptr where this CPU (or compiler) has none.
DenseKernel dense_avx2();
/// The fastest kernel this CPU runs.
DenseKernel best_dense_kernel();

}  // namespace needlesteer::nn::detail
