#pragma once
#include "core/layers.hpp"
// The iso-constraint Jacobian (paper eq. 10): column i of J (8 x 6) is
//   (E(X moved by +delta_i e_i) - E(X moved by -delta_i e_i)) / (2 delta_i),
// E = diag(w) T the weighted objectives after the prepared step finished with the base at the
// perturbed pose (ObjectiveProbe), e_i a world axis of EEF translation (i < 3, delta = translation
// step) or rotation (i >= 3, delta = rotation step), applied with Pose::moved_by.
#include <Eigen/Core>

#include "control/controller.hpp"
#include "control/objectives.hpp"

namespace needlesteer::control {

using Mat86 = Eigen::Matrix<double, 8, 6>;

struct FdJacobian {
  Mat86 J = Mat86::Zero();     // weighted objectives per EEF increment (m/m, m/rad)
  Vec8 center = Vec8::Zero();  // E at X: evaluated there (held set), or the mean of the 12 (to second order)
};

/// The probe evaluations of eq. 10 around `eef` (12, and the one at `eef` with kHeld).
FdJacobian central_difference_jacobian(const ObjectiveProbe& probe, const Pose& eef, double translation_step,
                                       double rotation_step, const ObjectiveWeights& weights,
                                       ProbeSet set = ProbeSet::kSolved);

/// The world increment of EEF axis i (0-2 translation, 3-5 rotation) of size `step`.
Vec6 axis_increment(int i, double step);

}  // namespace needlesteer::control
