#include "robot/ideal_robot.hpp"
#include "core/layers.hpp"

#include <string>

#include "core/error.hpp"
#include "core/trial.hpp"
#include "robot/pose_speed_limiter.hpp"

namespace needlesteer::robot {

void require_finite_pose(const Pose& pose, const char* what) {
  if (!pose.p.allFinite() || !pose.R.allFinite()) throw NumericalError(std::string(what) + ": non-finite EEF pose");
}

IdealRobot::IdealRobot(const RobotConfig& c)
    : max_linear_speed_(c.max_linear_speed), max_angular_speed_(c.max_angular_speed) {
  if (!(max_linear_speed_ > 0)) throw InputError("robot.max_linear_speed", "must be > 0 m/s");
  if (!(max_angular_speed_ > 0)) throw InputError("robot.max_angular_speed", "must be > 0 rad/s");
}

void IdealRobot::reset(const Pose& initial, std::uint64_t /*trial_seed: the ideal robot has no noise*/) {
  if (!initial.p.allFinite() || !initial.R.allFinite()) throw InputError("robot", "non-finite initial EEF pose");
  actual_ = command_ = initial;
  t_ = 0.0;
}

void IdealRobot::command(const Pose& target, double /*t: no latency*/) {
  require_finite_pose(target, "ideal robot command");
  command_ = target;
}

void IdealRobot::advance(double dt) {
  NS_CHECK(dt >= 0, "advance by a negative time");
  actual_ = step_towards(actual_, command_, max_linear_speed_ * dt, max_angular_speed_ * dt);
  t_ += dt;
}

Vec6 IdealRobot::joints() const { return Vec6::Constant(kNaN); }

}  // namespace needlesteer::robot
