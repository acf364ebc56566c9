#pragma once
#include "core/layers.hpp"
// Cholesky factorization of a symmetric positive definite block-tridiagonal matrix with 6 x 6
// blocks (the needle's A_ff: each beam element couples two neighbouring nodes), A = L L^T with
//   L_ii = chol(A_ii - L_i,i-1 L_i,i-1^T),  L_i+1,i = A_i+1,i L_ii^-T.
// O(n) in the nodes where a dense factorization is O(n^3): for 12 free nodes it replaces a 72 x 72
// LDLT, and each solve touches 2 blocks a node instead of 72 x 72 entries.
#include <Eigen/Core>
#include <vector>

namespace needlesteer::fem {

class BlockTridiagonalCholesky {
 public:
  using Mat6 = Eigen::Matrix<double, 6, 6>;

  /// Factorizes the block tridiagonal of `a` ((6 n) x (6 n); entries outside the band are not
  /// read). False when a pivot block is not positive definite.
  bool compute(const Eigen::MatrixXd& a);
  /// x <- A^-1 x for each column of `x` (6 n rows).
  void solve_in_place(Eigen::Ref<Eigen::MatrixXd> x) const;
  void solve_in_place(Eigen::Ref<Eigen::VectorXd> x) const;
  /// Exact-match overloads, so plain vectors and matrices do not make the Ref overloads ambiguous.
  void solve_in_place(Eigen::VectorXd& x) const { solve_in_place(Eigen::Ref<Eigen::VectorXd>(x)); }
  void solve_in_place(Eigen::MatrixXd& x) const { solve_in_place(Eigen::Ref<Eigen::MatrixXd>(x)); }
  int blocks() const { return static_cast<int>(diag_.size()); }

 private:
  std::vector<Mat6> diag_;  // L_ii (lower triangular)
  std::vector<Mat6> sub_;   // L_i+1,i
};

}  // namespace needlesteer::fem
