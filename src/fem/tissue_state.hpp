#pragma once
#include "core/layers.hpp"
// The per-trial state of one tissue body: positions, velocities, element rotations, and the
// prescribed positions of the fixed nodes at the end of the current step. Plain values: copying
// it is a save, assigning it back a restore (the iso-constraint controller does that 12 times
// per control step). Never touches the model.
#include <Eigen/Core>
#include <vector>

#include "core/pose.hpp"
#include "fem/tissue_model.hpp"

namespace needlesteer::fem {

struct TissueState {
  Eigen::VectorXd x;             // (3n) m, current node positions
  Eigen::VectorXd v;             // (3n) m/s
  std::vector<Mat3> rotations;   // (n_tets) element rotations of x (updated by update_rotations)
  Eigen::VectorXd fixed_target;  // (3 n_fixed) m: where each fixed node must be at the end of the step

  /// Undeformed, at rest, fixed nodes held at their rest positions.
  static TissueState at_rest(const TissueModel& model);

  /// Prescribes the end-of-step positions of all fixed nodes by a rigid motion of their rest
  /// positions (the moving gel), or per node ((3 n_fixed) m, in fixed_nodes() order: respiration).
  void set_fixed_motion(const TissueModel& model, const Pose& pose);
  void set_fixed_targets(const Eigen::VectorXd& targets);
};

}  // namespace needlesteer::fem
