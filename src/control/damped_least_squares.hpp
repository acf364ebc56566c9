#pragma once
#include "core/layers.hpp"
// The damped (Tikhonov) least-squares step shared by the inverse-FE controllers (eq. 8-9):
//   Delta X = argmin ||e + J Delta X||^2 + damping^2 Delta X^T S Delta X,
//   S = diag(1, 1, 1, l^2, l^2, l^2), l = rotation_length (m/rad),
// i.e. (J^T J + damping^2 S) Delta X = -J^T e. With damping 0 it is the minimum-norm solution
// (pseudo-inverse, eq. 9).
#include <Eigen/Core>

#include "control/controller_config.hpp"
#include "core/pose.hpp"
#include "robot/robot_config.hpp"

namespace needlesteer::control {

/// J (k x 6): weighted objective rows per EEF increment (m/m, m/rad); e (k) the weighted
/// objective values. Returns Delta X (6: m, rad), world frame, not yet scaled by gain.
Vec6 damped_least_squares(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                          const InverseSolveConfig& config);

}  // namespace needlesteer::control

namespace needlesteer::control {

/// The step within the robot's reach of one period (a trust region): the damped least-squares
/// step above with the smallest damping >= config.damping for which
///   max(|dp| / max_translation, |dr| / max_rotation) <= 1.
/// The undamped Gauss-Newton step of a poorly observed direction (after puncture the tip's
/// lateral position barely moves with the base in one step) is huge; scaling it down to the limit
/// keeps that direction and drops the others, while raising the damping until the step fits keeps
/// the best step of the allowed size (Levenberg-Marquardt with the speed limits as trust radius).
/// roll_axis (non-zero): a stiff penalty on rotation about it (see inverse_step).
Vec6 bounded_least_squares(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                           const InverseSolveConfig& config, double max_translation, double max_rotation,
                           const Vec3& roll_axis = Vec3::Zero());

}  // namespace needlesteer::control

namespace needlesteer::control {

/// The step config.limit asks for: bounded_least_squares with the robot's limits over dt
/// (trust-region) or damped_least_squares (scale; the caller clamps with limit_increment).
/// roll_axis (the needle axis at the base; zero: none): rotation about it is held to ~0 in the
/// trust-region step, since no objective responds to it.
Vec6 inverse_step(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& e,
                  const InverseSolveConfig& config, const RobotConfig& robot, double dt,
                  const Vec3& roll_axis = Vec3::Zero());

}  // namespace needlesteer::control
