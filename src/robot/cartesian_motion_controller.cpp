#include "robot/cartesian_motion_controller.hpp"
#include "core/layers.hpp"

#include <Eigen/Cholesky>
#include <string>

#include "core/error.hpp"

namespace needlesteer::robot {
namespace {

Vec3 clamped(const Vec3& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Vec3(v * (max_norm / n)) : v;
}

}  // namespace

CartesianMotionController::CartesianMotionController(const Ur3eConfig& c, const Ur3eKinematics& kinematics)
    : kin_(kinematics), T_(c.internal_period), iterations_(c.iterations), damping_(c.damping) {
  kp_ << Vec3::Constant(c.p_translation), Vec3::Constant(c.p_rotation);
  kd_ << Vec3::Constant(c.d_translation), Vec3::Constant(c.d_rotation);
  kp_ *= c.error_scale;
  kd_ *= c.error_scale;
  constexpr double kTinyInertia = 1e-6;  // FZI's ip_min for the light links
  mass_.setConstant(c.link_mass);
  rot_inertia_.setConstant(kTinyInertia);
  mass_[5] = c.eef_mass;
  rot_inertia_[5] = c.eef_inertia;
}

void CartesianMotionController::reset(const Vec6& q) {
  q_ = q;
  v_.setZero();
  e_prev_.setZero();
  have_prev_ = false;
}

Mat6 CartesianMotionController::inertia(const Ur3eFrames& f) const {
  Mat6 H = Mat6::Zero();
  for (int body = 1; body <= 6; ++body) {
    // Point mass at the origin of frame `body`, moved by joints 1..body.
    const Mat6 J = ur3e_point_jacobian(f, f[body].p, body);
    H.noalias() += mass_[body - 1] * J.topRows<3>().transpose() * J.topRows<3>();
    H.noalias() += rot_inertia_[body - 1] * J.bottomRows<3>().transpose() * J.bottomRows<3>();
  }
  return H;
}

const Vec6& CartesianMotionController::update(const Vec6& q_measured, const Pose& target) {
  q_ = q_measured;
  for (int it = 0; it < iterations_; ++it) {
    ur3e_frames(q_, frames_);
    const Pose x = kin_.eef_pose(frames_);
    Vec6 e;
    e << clamped(target.p - x.p, 1.0), clamped(so3_log(target.R * x.R.transpose()), 1.0);
    const Vec6 de = have_prev_ ? Vec6((e - e_prev_) / T_) : Vec6::Zero();
    e_prev_ = e;
    have_prev_ = true;
    const Vec6 f = kp_.cwiseProduct(e) + kd_.cwiseProduct(de);
    const Mat6 J = ur3e_point_jacobian(frames_, x.p);
    const Vec6 qdd = inertia(frames_).ldlt().solve(J.transpose() * f);
    q_ += v_ * T_;
    v_ = damping_ * (v_ + qdd * T_);
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(q_[i]) || !std::isfinite(v_[i]))
        throw NumericalError("UR3e Cartesian controller: non-finite joint state");
      if (std::abs(q_[i]) > ur3e::kMaxJointPosition[i])
        throw NumericalError("UR3e joint " + std::to_string(i + 1) + " reached its position limit (" +
                             std::to_string(q_[i]) + " rad)");
    }
  }
  return q_;
}

}  // namespace needlesteer::robot
