#include "control/damped_least_squares.hpp"
#include "core/layers.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace needlesteer::control {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;

Vec6 solve_damped(const Mat6& JtJ, const Vec6& rhs, double damping, double rotation_length) {
  Mat6 N = JtJ;
  const double d2 = damping * damping, l2 = rotation_length * rotation_length;
  for (int i = 0; i < 3; ++i) {
    N(i, i) += d2;
    N(i + 3, i + 3) += d2 * l2;
  }
  Eigen::LDLT<Mat6> ldlt(N);
  const Vec6 x = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !x.allFinite())
    throw NumericalError("inverse step: damped least squares failed");
  return x;
}

void check_inputs(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e) {
  NS_CHECK(J.cols() == 6 && J.rows() == e.size(), "least squares step: J must be (k x 6) with k = e.size()");
  if (!J.allFinite() || !e.allFinite()) throw NumericalError("inverse step: non-finite Jacobian or objectives");
}

}  // namespace

Vec6 damped_least_squares(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                          const InverseSolveConfig& config) {
  check_inputs(J, e);
  if (!(config.damping > 0.0)) return J.completeOrthogonalDecomposition().solve(-e);
  return solve_damped(J.transpose() * J, -(J.transpose() * e), config.damping, config.rotation_length);
}

Vec6 bounded_least_squares(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                           const InverseSolveConfig& config, double max_translation, double max_rotation,
                           const Vec3& roll_axis) {
  check_inputs(J, e);
  NS_CHECK(max_translation > 0.0 && max_rotation > 0.0, "bounded_least_squares: limits must be positive");
  Mat6 JtJ = J.transpose() * J;
  if (roll_axis.norm() > 0.0) {
    // No objective sees a rotation about the needle's own axis (the tip is symmetric), so its
    // finite-difference column is noise: a stiff penalty keeps the step out of it.
    const Vec3 a = roll_axis.normalized();
    const double stiff = 1e2 * (JtJ.diagonal().maxCoeff() + 1e-300);
    JtJ.bottomRightCorner<3, 3>() += stiff * (a * a.transpose());
  }
  const Vec6 rhs = -(J.transpose() * e);
  auto reach = [&](const Vec6& x) {
    return std::max(x.head<3>().norm() / max_translation, x.tail<3>().norm() / max_rotation);
  };
  // A floor on the damping keeps N definite when J has a null direction (the needle's roll).
  const double floor = std::max(config.damping, 1e-9 * std::sqrt(JtJ.diagonal().maxCoeff() + 1e-300));
  Vec6 x = solve_damped(JtJ, rhs, floor, config.rotation_length);
  if (reach(x) <= 1.0) return x;
  // |x(mu)| falls monotonically with mu: bracket, then bisect on log(mu) (each try is a 6 x 6 LDLT).
  double lo = floor, hi = floor;
  Vec6 x_hi = x;
  for (int k = 0; k < 200 && reach(x_hi) > 1.0; ++k) {
    lo = hi;
    hi *= 4.0;
    x_hi = solve_damped(JtJ, rhs, hi, config.rotation_length);
  }
  for (int k = 0; k < 40; ++k) {
    const double mid = std::sqrt(lo * hi);
    const Vec6 xm = solve_damped(JtJ, rhs, mid, config.rotation_length);
    if (reach(xm) > 1.0) {
      lo = mid;
    } else {
      hi = mid;
      x_hi = xm;
    }
    if (hi / lo < 1.0 + 1e-3) break;
  }
  return x_hi;
}

Vec6 inverse_step(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                  const InverseSolveConfig& config, const RobotConfig& robot, double dt, const Vec3& roll_axis) {
  if (config.limit == StepLimit::kScale) return damped_least_squares(J, e, config);
  return bounded_least_squares(J, e, config, robot.max_linear_speed * dt, robot.max_angular_speed * dt, roll_axis);
}

}  // namespace needlesteer::control
