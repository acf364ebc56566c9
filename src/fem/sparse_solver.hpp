#pragma once
#include "core/layers.hpp"
// Sparse direct solvers for symmetric positive definite systems behind one class:
// Eigen SimplicialLDLT, CHOLMOD simplicial LDLT, CHOLMOD supernodal LLT (each object owns its
// own cholmod_common: one solver per trial is thread-safe by construction). The symbolic
// analysis is done once per pattern (analyze), the numeric factorization (factorize) is
// repeated on new values of the same pattern.
#include <Eigen/Core>
#include <memory>
#include <string_view>

#include "fem/sparse_block_pattern.hpp"

namespace needlesteer::fem {

enum class SparseBackend { kEigenLdlt, kCholmodSimplicial, kCholmodSupernodal };

/// "eigen-ldlt" | "cholmod-simplicial" | "cholmod-supernodal" | "auto" (chosen by the number of
/// unknowns from bench/tissue_solver_bench.cpp measurements). InputError on another name.
SparseBackend sparse_backend_from_name(std::string_view name, int num_unknowns);
std::string_view sparse_backend_name(SparseBackend backend);

class SparseSolver {
 public:
  explicit SparseSolver(SparseBackend backend);
  ~SparseSolver();
  SparseSolver(const SparseSolver&) = delete;
  SparseSolver& operator=(const SparseSolver&) = delete;
  SparseSolver(SparseSolver&&) noexcept;
  SparseSolver& operator=(SparseSolver&&) noexcept;

  SparseBackend backend() const { return backend_; }
  /// Symbolic analysis (ordering, elimination tree) of A's pattern (both triangles stored).
  void analyze(const SparseMatrix& A);
  /// Numeric factorization of A (same pattern as analyze). NumericalError when A is not
  /// positive definite.
  void factorize(const SparseMatrix& A);
  bool factorized() const { return factorized_; }

  /// x = A^-1 b for one right-hand side (x may alias nothing of b).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const;
  /// X = A^-1 B column by column block (many right-hand sides).
  void solve_many(const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::Ref<Eigen::MatrixXd> X) const;

 private:
  struct Impl;
  SparseBackend backend_;
  std::unique_ptr<Impl> impl_;
  bool factorized_ = false;
};

}  // namespace needlesteer::fem
