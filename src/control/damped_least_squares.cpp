#include "control/damped_least_squares.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "core/error.hpp"

namespace needlesteer {

Vec6 damped_least_squares(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                          const InverseSolveConfig& config) {
  NS_CHECK(J.cols() == 6 && J.rows() == e.size(), "damped_least_squares: J must be (k x 6) with k = e.size()");
  if (!J.allFinite() || !e.allFinite()) throw NumericalError("inverse step: non-finite Jacobian or objectives");
  if (!(config.damping > 0.0)) return J.completeOrthogonalDecomposition().solve(-e);
  Eigen::Matrix<double, 6, 6> N = J.transpose() * J;
  const double d2 = config.damping * config.damping, l2 = config.rotation_length * config.rotation_length;
  for (int i = 0; i < 3; ++i) {
    N(i, i) += d2;
    N(i + 3, i + 3) += d2 * l2;
  }
  const Vec6 rhs = -(J.transpose() * e);
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(N);
  const Vec6 x = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !x.allFinite()) throw NumericalError("inverse step: damped least squares failed");
  return x;
}

}  // namespace needlesteer
