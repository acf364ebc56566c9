#pragma once
#include "core/layers.hpp"
// The UR3e arm driven by the FZI-style Cartesian motion controller (docs/model.md#robot, issue 4).
// Signal path of a command (sim frame -> robot base frame through the registration):
//   command(target_sim, t) -> base^-1 target -> delay line (latency) -> speed limiter
//   (max_linear_speed / max_angular_speed, per controller period) -> Cartesian motion
//   controller at controller_rate -> joint position command -> arm joints (each moving at most
//   joint_speed_scale * UR3e joint speed limit) -> FK -> base * EEF pose + noise = actual pose.
// The arm is taken to track its joint position command within the speed limits (the UR servo
// is fast compared with the controller; its delay is part of `latency`).
// Registration: mounting "auto" places the base so the initial EEF pose is reached at the home
// joints (0, -90, 90, -90, -90, 0) deg; "fixed" uses base_position / base_rotation and the IK
// branch nearest the home joints (InputError if the pose is out of reach).
// During a trial: a command outside the workspace (no IK solution within the joint limits), a
// joint position limit or a Jacobian singular value below min_singular_value throws
// NumericalError. Noise: each advance() draws an EEF position offset, normal per axis with
// sigma = repeatability / 3 clipped to +-repeatability, from the trial's kRobotNoise stream.
#include "core/rng.hpp"
#include "robot/cartesian_motion_controller.hpp"
#include "robot/delay_line.hpp"
#include "robot/robot.hpp"
#include "robot/ur3e_kinematics.hpp"

namespace needlesteer::robot {

class Ur3eRobot final : public Robot {
 public:
  explicit Ur3eRobot(const RobotConfig& config);

  std::unique_ptr<Robot> clone() const override { return std::make_unique<Ur3eRobot>(*this); }
  void reset(const Pose& initial_eef_sim, std::uint64_t trial_seed) override;
  void command(const Pose& target_sim, double t) override;
  void advance(double dt) override;
  Pose actual_pose() const override { return actual_sim_; }
  Pose commanded_pose() const override { return command_sim_; }
  Vec6 joints() const override { return q_; }
  double time() const override { return t_; }

  /// Robot base pose in the simulation frame (the registration), valid after reset().
  const Pose& base_pose() const { return base_; }
  const Ur3eKinematics& kinematics() const { return kin_; }
  /// Joint speeds (rad/s) over the last controller period.
  const Vec6& joint_speeds() const { return qdot_; }
  /// Largest joint speed / its limit seen since reset (<= 1 by construction).
  double peak_joint_speed_ratio() const { return peak_speed_ratio_; }
  /// Smallest singular value of the EEF Jacobian (m) at the current joints.
  double min_singular_value() const;

 private:
  void controller_tick();
  void update_actual_pose();

  Ur3eConfig cfg_;
  double max_linear_speed_, max_angular_speed_;  // m/s, rad/s
  Ur3eKinematics kin_;
  CartesianMotionController controller_;
  DelayLine delay_;       // base-frame targets
  double period_;         // s, controller period
  Vec6 max_joint_step_;   // rad per controller period
  Pose base_, base_inv_;  // sim <- base and its inverse
  Pose setpoint_;         // speed-limited controller target, base frame
  Pose command_sim_, actual_sim_;
  Vec6 q_ = Vec6::Zero(), qdot_ = Vec6::Zero();
  Vec3 noise_ = Vec3::Zero();
  Rng rng_{0};
  long long ticks_ = 0;
  double t_ = 0.0;
  double peak_speed_ratio_ = 0.0;
};

}  // namespace needlesteer::robot
