#pragma once
#include "core/layers.hpp"
// A Cartesian motion controller in the style of the FZI cartesian_controllers
// (docs/references.md#fzi-cartesian_controllers; Scherzinger et al., IROS 2017 "forward dynamics compliance control").
// Each controller update (driver rate, 500 Hz by default):
//   the virtual model's joints are set to the measured joints (its velocity is kept);
//   `iterations` times, with the fixed internal period T (0.02 s):
//     e  = [p_target - p ; log(R_target R^T)], each part clamped to 1 m / 1 rad
//     f  = error_scale (Kp e + Kd de/dt)                        (wrench at the EEF)
//     qdd = H(q)^-1 J(q)^T f                                    (virtual model forward dynamics)
//     q += v T;  v = damping (v + qdd T)                        (forward Euler, 10 % damping)
//   the virtual joints are the joint position command sent to the arm.
// The virtual model: a point mass at each DH frame origin, link_mass (0.1 kg) with a tiny
// inertia for links 1-5 and eef_mass (1 kg) with inertia eef_inertia I3 for link 6, so the
// Cartesian behaviour is set by the last link (FZI's "generic model").
// Because the internal period does not depend on wall time, the response speed scales with
// the update rate and the number of iterations, as on the real controller.
#include "core/pose.hpp"
#include "robot/robot_config.hpp"
#include "robot/ur3e_kinematics.hpp"

namespace needlesteer::robot {

class CartesianMotionController {
 public:
  CartesianMotionController(const Ur3eConfig& config, const Ur3eKinematics& kinematics);

  /// At rest at joints q (rad).
  void reset(const Vec6& q);
  /// One controller update towards `target` (EEF pose, robot base frame) from the measured
  /// joints; returns the joint position command (rad). Throws NumericalError when the virtual
  /// model leaves the joint position limits or becomes non-finite.
  const Vec6& update(const Vec6& q_measured, const Pose& target);

  const Vec6& virtual_velocity() const { return v_; }  // rad per internal second

  /// Joint-space inertia H(q) (6x6, kg m^2) of the virtual model.
  Mat6 inertia(const Ur3eFrames& frames) const;

 private:
  Ur3eKinematics kin_;
  double T_;  // internal period (s)
  int iterations_;
  double damping_;
  Vec6 kp_, kd_;  // error_scale included; (N/m x3, N m/rad x3) and (N s/m x3, N m s/rad x3)
  Eigen::Matrix<double, 6, 1> mass_, rot_inertia_;  // per link
  Vec6 q_ = Vec6::Zero(), v_ = Vec6::Zero(), e_prev_ = Vec6::Zero();
  bool have_prev_ = false;
  Ur3eFrames frames_;
};

}  // namespace needlesteer::robot
