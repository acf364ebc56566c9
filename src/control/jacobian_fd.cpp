#include "control/jacobian_fd.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"

namespace needlesteer::control {

Vec6 axis_increment(int i, double step) {
  NS_CHECK(i >= 0 && i < 6, "axis_increment: axis out of range");
  Vec6 d = Vec6::Zero();
  d[i] = step;
  return d;
}

FdJacobian central_difference_jacobian(const ObjectiveProbe& probe, const Pose& eef, double translation_step,
                                       double rotation_step, const ObjectiveWeights& weights) {
  NS_CHECK(translation_step > 0.0 && rotation_step > 0.0, "central_difference_jacobian: steps must be positive");
  FdJacobian out;
  for (int i = 0; i < 6; ++i) {
    const double step = i < 3 ? translation_step : rotation_step;
    const Vec8 plus = weighted_objectives(probe.evaluate(eef.moved_by(axis_increment(i, step))), weights);
    const Vec8 minus = weighted_objectives(probe.evaluate(eef.moved_by(axis_increment(i, -step))), weights);
    out.J.col(i) = (plus - minus) / (2.0 * step);
    out.center += plus + minus;
  }
  out.center /= 12.0;
  if (!out.J.allFinite()) throw NumericalError("iso-constraint: non-finite Jacobian");
  return out;
}

}  // namespace needlesteer::control
