#pragma once
#include "core/layers.hpp"
// Per-trial state of the needle beam: copyable by value (a few kB for 13 nodes), never touches
// the model. Node orientations are rotation matrices R_i (node frame -> world; the node frame's
// x axis is the local needle axis); at rest every R_i equals the base rotation.
#include <vector>

#include <Eigen/Core>

#include "core/pose.hpp"
#include "fem/beam_model.hpp"

namespace needlesteer::fem {

/// Co-rotational frame of one element, a function of its two nodes (fem/beam_element.hpp).
struct ElementFrame {
  Mat3 R = Mat3::Identity();    // columns e1 (along the chord), e2, e3, world frame
  double chord = 0;             // current chord length l (m)
  Vec3 theta_a = Vec3::Zero();  // local rotation of node a relative to the frame (rad, frame axes)
  Vec3 theta_b = Vec3::Zero();  // local rotation of node b (rad, frame axes)
};

struct BeamState {
  Pose base;                         // clamp pose: node 0 sits at base.p with R_0 = base.R
  std::vector<Vec3> x;               // (n) node positions, world (m)
  std::vector<Mat3> R;               // (n) node rotations, node frame -> world
  Eigen::VectorXd v;                 // (6n) node velocities [m/s, rad/s], world frame
  std::vector<ElementFrame> frames;  // (n - 1) cache of element frames; see update_frames

  const Vec3& tip() const { return x.back(); }
  /// The tip node's axis (unit): the direction the needle points at its tip.
  Vec3 tip_direction() const { return R.back().col(0); }
};

/// The undeformed needle at rest with its base at `base`.
BeamState make_rest_state(const BeamModel& model, const Pose& base);
/// Recomputes the element frame cache after x or R changed (every function here keeps it current).
void update_frames(const BeamModel& model, BeamState& state);
/// Moves the whole beam rigidly so that its base lands on `base` (keeps the deformation).
void place_base_rigidly(const BeamModel& model, BeamState& state, const Pose& base);
/// Applies a displacement increment dq (6n, world: [m, rad] per node): x += dx, R <- exp(dr) R.
/// The base pose follows node 0. Velocities are left unchanged.
void apply_displacement(const BeamModel& model, BeamState& state, const Eigen::Ref<const Eigen::VectorXd>& dq);

}  // namespace needlesteer::fem
