#pragma once
#include "core/layers.hpp"
// UR3e kinematics from the official standard-DH table (docs/references.md#ur3e: Universal Robots ROS 2
// description, config/ur3e): T_{i-1,i} = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
// Frame 0 is the robot base, frame 6 the flange (tool0). The EEF (needle base) is a fixed tool
// frame on the flange. Joint vectors are Vec6 in rad; positions in m.
//
// Inverse kinematics: the analytic UR closed form (wrist-partitioned: q1 from the wrist-centre
// offset d4, q5 from the height along joint 2's axis, q6 from the orientation, q2..q4 from the
// planar 3R arm), giving up to 8 branches (shoulder x wrist x elbow). It is exact (FK(IK) to
// ~1e-12, no iterations, no convergence failures), and choosing the branch nearest the current
// joints -- with each angle taken modulo 2 pi closest to the current value within the joint
// limits -- keeps the arm on one branch during a trial. Damped least squares was not chosen:
// it can converge to another branch or stall near singularities without saying so.
#include <array>
#include <numbers>
#include <optional>

#include "core/pose.hpp"

namespace needlesteer::robot {

using Mat6 = Eigen::Matrix<double, 6, 6>;

namespace ur3e {
inline constexpr double kPi = std::numbers::pi;
inline constexpr std::array<double, 6> kA = {0.0, -0.24355, -0.2132, 0.0, 0.0, 0.0};          // m
inline constexpr std::array<double, 6> kD = {0.15185, 0.0, 0.0, 0.13105, 0.08535, 0.0921};    // m
inline constexpr std::array<double, 6> kAlpha = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};  // rad
/// Joint speed limits (rad/s): 180 deg/s for joints 1-3, 360 deg/s for joints 4-6.
inline constexpr std::array<double, 6> kMaxJointSpeed = {kPi, kPi, kPi, 2 * kPi, 2 * kPi, 2 * kPi};
/// Joint position limits (rad, symmetric): +-360 deg, elbow +-180 deg.
inline constexpr std::array<double, 6> kMaxJointPosition = {2 * kPi, 2 * kPi, kPi, 2 * kPi, 2 * kPi, 2 * kPi};
/// A well-conditioned working configuration (elbow up, wrist 2 at -90 deg).
inline Vec6 home_joints() {
  Vec6 q;
  q << 0.0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0.0;
  return q;
}
}  // namespace ur3e

/// One DH transform T_{i-1,i}(q) of joint i (0-based index).
Pose ur3e_dh_transform(int joint, double q);

/// Poses of DH frames 0..6 in the base frame (frames[0] is the identity, frames[6] the flange).
using Ur3eFrames = std::array<Pose, 7>;
void ur3e_frames(const Vec6& q, Ur3eFrames& frames);
Pose ur3e_flange_pose(const Vec6& q);

/// Geometric Jacobian (6x6) of a point rigidly attached to the last link at `point` (base
/// frame): rows (linear velocity of the point; angular velocity), base frame.
Mat6 ur3e_point_jacobian(const Ur3eFrames& frames, const Vec3& point, int n_joints = 6);

/// All analytic IK solutions of a flange pose (base frame), angles in (-pi, pi]. `q6_singular`
/// is used for q6 when the wrist is singular (sin q5 ~ 0). Returns how many were written.
int ur3e_ik_all(const Pose& flange, double q6_singular, std::array<Vec6, 8>& solutions);

/// The IK solution nearest `q_ref` (each angle moved by multiples of 2 pi to be nearest its
/// reference and within the joint limits). nullopt when the pose is unreachable.
std::optional<Vec6> ur3e_ik_nearest(const Pose& flange, const Vec6& q_ref);

/// UR3e kinematics of the EEF: the flange followed by a fixed tool transform.
class Ur3eKinematics {
 public:
  explicit Ur3eKinematics(const Pose& tool = Pose::identity()) : tool_(tool), tool_inv_(tool.inverse()) {}
  const Pose& tool() const { return tool_; }
  Pose eef_pose(const Vec6& q) const { return ur3e_flange_pose(q) * tool_; }
  /// EEF pose from precomputed frames.
  Pose eef_pose(const Ur3eFrames& frames) const { return frames[6] * tool_; }
  /// Geometric Jacobian of the EEF (linear velocity of its origin; angular velocity).
  Mat6 jacobian(const Vec6& q) const;
  std::optional<Vec6> ik_nearest(const Pose& eef, const Vec6& q_ref) const {
    return ur3e_ik_nearest(eef * tool_inv_, q_ref);
  }

 private:
  Pose tool_, tool_inv_;
};

/// True when every joint is within its position limit.
bool ur3e_within_limits(const Vec6& q);

}  // namespace needlesteer::robot
