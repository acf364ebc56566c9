#include "robot/ur3e_robot.hpp"
#include "core/layers.hpp"

#include <Eigen/Eigenvalues>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "robot/ideal_robot.hpp"
#include "robot/pose_speed_limiter.hpp"

namespace needlesteer::robot {
namespace {

void require(bool ok, const char* key, const char* what) {
  if (!ok) throw InputError(std::string("robot.ur3e.") + key, what);
}

const Ur3eConfig& validated(const Ur3eConfig& c) {
  require(c.controller_rate > 0, "controller_rate", "must be > 0 Hz");
  require(c.iterations >= 1, "iterations", "must be >= 1");
  require(c.internal_period > 0, "internal_period", "must be > 0 s");
  require(c.error_scale > 0, "error_scale", "must be > 0");
  require(c.p_translation >= 0 && c.p_rotation >= 0 && c.d_translation >= 0 && c.d_rotation >= 0, "p_/d_ gains",
          "must be >= 0");
  require(c.damping >= 0 && c.damping <= 1, "damping", "must be in [0, 1]");
  require(c.link_mass > 0 && c.eef_mass > 0 && c.eef_inertia > 0, "link_mass/eef_mass/eef_inertia", "must be > 0");
  require(c.latency >= 0, "latency", "must be >= 0 s");
  require(c.repeatability >= 0, "repeatability", "must be >= 0 m");
  require(c.joint_speed_scale > 0 && c.joint_speed_scale <= 1, "joint_speed_scale", "must be in (0, 1]");
  require(c.min_singular_value >= 0, "min_singular_value", "must be >= 0");
  require(c.mounting == "auto" || c.mounting == "fixed", "mounting", "must be auto or fixed");
  require(c.base_position.allFinite() && c.base_rotation.allFinite() && c.tool_position.allFinite() &&
              c.tool_rotation.allFinite(),
          "base_/tool_ pose", "must be finite");
  return c;
}

std::string fmt(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ") m";
  return s.str();
}

}  // namespace

Ur3eRobot::Ur3eRobot(const RobotConfig& c)
    : cfg_(validated(c.ur3e)),
      max_linear_speed_(c.max_linear_speed),
      max_angular_speed_(c.max_angular_speed),
      kin_(Pose{c.ur3e.tool_position, so3_exp(c.ur3e.tool_rotation)}),
      controller_(c.ur3e, kin_),
      delay_(c.ur3e.latency),
      period_(1.0 / c.ur3e.controller_rate) {
  if (!(max_linear_speed_ > 0)) throw InputError("robot.max_linear_speed", "must be > 0 m/s");
  if (!(max_angular_speed_ > 0)) throw InputError("robot.max_angular_speed", "must be > 0 rad/s");
  for (int i = 0; i < 6; ++i) max_joint_step_[i] = cfg_.joint_speed_scale * ur3e::kMaxJointSpeed[i] * period_;
}

void Ur3eRobot::reset(const Pose& initial, std::uint64_t trial_seed) {
  if (!initial.p.allFinite() || !initial.R.allFinite()) throw InputError("robot", "non-finite initial EEF pose");
  const Vec6 home = ur3e::home_joints();
  if (cfg_.mounting == "auto") {
    base_ = initial * kin_.eef_pose(home).inverse();
    q_ = home;
  } else {
    base_ = Pose{cfg_.base_position, so3_exp(cfg_.base_rotation)};
    const Pose in_base = base_.inverse() * initial;
    const auto q = kin_.ik_nearest(in_base, home);
    if (!q)
      throw InputError("robot.ur3e.base_position",
                       "the initial EEF pose is out of reach of the UR3e (EEF at " + fmt(in_base.p) +
                           " in the robot base frame; reach about 0.5 m from the shoulder)");
    q_ = *q;
  }
  base_inv_ = base_.inverse();
  if (min_singular_value() < cfg_.min_singular_value)
    throw InputError("robot.ur3e", "the initial EEF pose is a singular UR3e configuration");
  controller_.reset(q_);
  setpoint_ = kin_.eef_pose(q_);
  delay_.reset(setpoint_);
  command_sim_ = initial;
  qdot_.setZero();
  noise_.setZero();
  rng_ = Rng::for_trial(trial_seed, rng_stream::kRobotNoise, 0);
  ticks_ = 0;
  t_ = 0.0;
  peak_speed_ratio_ = 0.0;
  update_actual_pose();
}

void Ur3eRobot::command(const Pose& target_sim, double t) {
  require_finite_pose(target_sim, "UR3e command");
  const Pose target = base_inv_ * target_sim;
  if (!kin_.ik_nearest(target, q_))
    throw NumericalError("UR3e command outside the workspace (EEF at " + fmt(target.p) +
                         " in the robot base frame has no joint solution within the limits)");
  command_sim_ = target_sim;
  delay_.push(target, t);
}

void Ur3eRobot::controller_tick() {
  const double tau = static_cast<double>(ticks_) * period_;
  setpoint_ = step_towards(setpoint_, delay_.output_at(tau), max_linear_speed_ * period_, max_angular_speed_ * period_);
  const Vec6& q_cmd = controller_.update(q_, setpoint_);
  // The arm follows its joint command within the joint speed limits.
  const Vec6 step = (q_cmd - q_).cwiseMax(-max_joint_step_).cwiseMin(max_joint_step_);
  q_ += step;
  qdot_ = step / period_;
  for (int i = 0; i < 6; ++i)
    peak_speed_ratio_ = std::max(peak_speed_ratio_, std::abs(step[i]) / (ur3e::kMaxJointSpeed[i] * period_));
  ++ticks_;
}

void Ur3eRobot::advance(double dt) {
  NS_CHECK(dt >= 0, "advance by a negative time");
  const double t_end = t_ + dt;
  // A controller period runs when it ends within this step (1 ns slack for summed periods).
  while (static_cast<double>(ticks_ + 1) * period_ <= t_end + 1e-9) controller_tick();
  t_ = t_end;
  if (min_singular_value() < cfg_.min_singular_value)
    throw NumericalError("UR3e reached a singular configuration (smallest Jacobian singular value " +
                         std::to_string(min_singular_value()) + " m)");
  if (cfg_.repeatability > 0) {
    const double r = cfg_.repeatability;
    for (int i = 0; i < 3; ++i) noise_[i] = std::clamp(rng_.normal(0.0, r / 3.0), -r, r);
  }
  update_actual_pose();
}

void Ur3eRobot::update_actual_pose() {
  actual_sim_ = base_ * kin_.eef_pose(q_);
  actual_sim_.p += noise_;
  require_finite_pose(actual_sim_, "UR3e");
}

double Ur3eRobot::min_singular_value() const {
  // sigma_min(J) = sqrt(lambda_min(J^T J)); J^T J is symmetric 6x6, cheap to diagonalize.
  const Mat6 J = kin_.jacobian(q_);
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(J.transpose() * J, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(eig.eigenvalues()[0], 0.0));
}

}  // namespace needlesteer::robot
