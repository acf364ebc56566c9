#pragma once
// The damped (Tikhonov) least-squares step shared by the inverse-FE controllers (eq. 8-9):
//   Delta X = argmin ||e + J Delta X||^2 + damping^2 Delta X^T S Delta X,
//   S = diag(1, 1, 1, l^2, l^2, l^2), l = rotation_length (m/rad),
// i.e. (J^T J + damping^2 S) Delta X = -J^T e. With damping 0 it is the minimum-norm solution
// (pseudo-inverse, eq. 9).
#include <Eigen/Core>

#include "control/controller_config.hpp"
#include "core/pose.hpp"

namespace needlesteer {

/// J (k x 6): weighted objective rows per EEF increment (m/m, m/rad); e (k) the weighted
/// objective values. Returns Delta X (6: m, rad), world frame, not yet scaled by gain.
Vec6 damped_least_squares(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                          const InverseSolveConfig& config);

}  // namespace needlesteer
