#pragma once
#include "core/layers.hpp"
// The ideal robot (gel experiments, paper IV.B): each advance(dt) the EEF moves to the
// command, at most max_linear_speed * dt in translation and max_angular_speed * dt in
// rotation. No latency, no noise, no joints (joints() is NaN). Works in the sim frame.
#include "robot/robot.hpp"

namespace needlesteer::robot {

class IdealRobot final : public Robot {
 public:
  explicit IdealRobot(const RobotConfig& config);

  std::unique_ptr<Robot> clone() const override { return std::make_unique<IdealRobot>(*this); }
  void reset(const Pose& initial_eef_sim, std::uint64_t trial_seed) override;
  void command(const Pose& target_sim, double t) override;
  void advance(double dt) override;
  Pose actual_pose() const override { return actual_; }
  Pose commanded_pose() const override { return command_; }
  Vec6 joints() const override;
  double time() const override { return t_; }

 private:
  double max_linear_speed_;   // m/s
  double max_angular_speed_;  // rad/s
  Pose actual_, command_;
  double t_ = 0.0;
};

/// Throws NumericalError naming `what` when the pose has a non-finite entry.
void require_finite_pose(const Pose& pose, const char* what);

}  // namespace needlesteer::robot
