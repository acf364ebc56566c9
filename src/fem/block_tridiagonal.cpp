#include "fem/block_tridiagonal.hpp"
#include "core/layers.hpp"

#include <Eigen/Cholesky>

#include "core/error.hpp"

namespace needlesteer::fem {

bool BlockTridiagonalCholesky::compute(const Eigen::MatrixXd& a) {
  NS_CHECK(a.rows() == a.cols() && a.rows() % 6 == 0, "BlockTridiagonalCholesky: not a square matrix of 6 x 6 blocks");
  const int n = static_cast<int>(a.rows() / 6);
  diag_.resize(n);
  sub_.resize(n > 0 ? n - 1 : 0);
  for (int i = 0; i < n; ++i) {
    Mat6 s = a.block<6, 6>(6 * i, 6 * i);
    if (i > 0) s.noalias() -= sub_[i - 1] * sub_[i - 1].transpose();
    const Eigen::LLT<Mat6> llt(s);
    if (llt.info() != Eigen::Success) return false;
    diag_[i] = llt.matrixL();
    if (i + 1 < n) {
      // L_i+1,i L_ii^T = A_i+1,i: solve L_ii X = A_i+1,i^T, then L_i+1,i = X^T.
      const Mat6 x = diag_[i].triangularView<Eigen::Lower>().solve(a.block<6, 6>(6 * (i + 1), 6 * i).transpose());
      sub_[i] = x.transpose();
    }
  }
  return true;
}

void BlockTridiagonalCholesky::solve_in_place(Eigen::Ref<Eigen::MatrixXd> x) const {
  const int n = blocks();
  NS_CHECK(x.rows() == 6 * n, "BlockTridiagonalCholesky: right-hand side of the wrong size");
  // L y = x, then L^T z = y.
  for (int i = 0; i < n; ++i) {
    if (i > 0) x.middleRows<6>(6 * i).noalias() -= sub_[i - 1] * x.middleRows<6>(6 * (i - 1));
    diag_[i].triangularView<Eigen::Lower>().solveInPlace(x.middleRows<6>(6 * i));
  }
  for (int i = n - 1; i >= 0; --i) {
    if (i + 1 < n) x.middleRows<6>(6 * i).noalias() -= sub_[i].transpose() * x.middleRows<6>(6 * (i + 1));
    diag_[i].transpose().triangularView<Eigen::Upper>().solveInPlace(x.middleRows<6>(6 * i));
  }
}

void BlockTridiagonalCholesky::solve_in_place(Eigen::Ref<Eigen::VectorXd> x) const {
  Eigen::Map<Eigen::MatrixXd> m(x.data(), x.size(), 1);
  solve_in_place(Eigen::Ref<Eigen::MatrixXd>(m));
}

}  // namespace needlesteer::fem
