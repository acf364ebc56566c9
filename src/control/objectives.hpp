#pragma once
#include "core/layers.hpp"
// The paper's objective vector T (eq. 6, 7, 12): what every controller drives to zero.
//   T = (e_x, e_y, e_z, theta_1, theta_2, e_rcm_x, e_rcm_y, e_rcm_z)
//   e_p     = q_target - q_tip                          (m, eq. 6)
//   theta_1 = arccos(o . t): trajectory tangent at the target vs tip direction (rad, eq. 7)
//   theta_2 = arccos(e . n): unit vector base -> entry point vs base direction   (rad, eq. 7)
//   e_rcm   = entry point - its closest point on the needle shaft (m, RCM objective)
// The controllers minimize E = weighted_objectives(T): diag(w) T, with an RCM weight that grows
// with the entry push (ObjectiveWeights::rcm_radius).
#include <span>

#include <Eigen/Core>

#include "control/controller_config.hpp"
#include "core/pose.hpp"

namespace needlesteer::control {

using Vec8 = Eigen::Matrix<double, 8, 1>;

/// What the objectives are computed from (all world frame).
struct ObjectiveInputs {
  Vec3 target = Vec3::Zero();           // q_target: the virtual target on the trajectory (m)
  Vec3 target_tangent = Vec3::UnitX();  // o: trajectory tangent at the target (any length > 0)
  std::span<const Vec3> needle;         // needle node positions, base first, tip last (m), >= 2 nodes
  Vec3 tip_direction = Vec3::UnitX();   // t: tip axis, pointing forward (any length > 0)
  Vec3 base_direction = Vec3::UnitX();  // n: needle axis at the base (EEF), base -> tip
  Vec3 entry_point = Vec3::Zero();      // the (current, moving) entry point (m)
};

struct Objectives {
  Vec3 e_p = Vec3::Zero();    // m
  double theta1 = 0.0;        // rad, in [0, pi]
  double theta2 = 0.0;        // rad, in [0, pi]
  Vec3 e_rcm = Vec3::Zero();  // m

  /// T in the paper's order (eq. 12).
  Vec8 vector() const;
};

/// arccos of the cosine between two vectors, NaN-free for rounding just outside [-1, 1].
/// Returns 0 if either vector is zero (no direction: no misalignment measurable).
double robust_angle(const Vec3& a, const Vec3& b);

/// Closest point to `x` on the polyline `nodes` (>= 1 node); optional arc length of that point.
Vec3 closest_point_on_polyline(std::span<const Vec3> nodes, const Vec3& x, double* abscissa = nullptr);

Objectives compute_objectives(const ObjectiveInputs& in);

/// The weighted vector E that the inverse controllers minimize: diag(w) T, except that the RCM
/// rows are weighted_rcm(e_rcm) (a weight growing with the push, ObjectiveWeights::rcm_radius).
Vec8 weighted_objectives(const Objectives& o, const ObjectiveWeights& w);

/// The RCM rows of E: rcm (1 + |e|^2 / rcm_radius^2) e (rcm e when rcm_radius is 0).
Vec3 weighted_rcm(const Vec3& e_rcm, const ObjectiveWeights& w);
/// d weighted_rcm / d e_rcm (3 x 3): rcm ((1 + |e|^2 / r^2) I + 2 e e^T / r^2).
Mat3 weighted_rcm_derivative(const Vec3& e_rcm, const ObjectiveWeights& w);

}  // namespace needlesteer::control
