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
                                       double rotation_step, const ObjectiveWeights& weights, ProbeSet set) {
  NS_CHECK(translation_step > 0.0 && rotation_step > 0.0, "central_difference_jacobian: steps must be positive");
  FdJacobian out;
  const bool held = set == ProbeSet::kHeld;
  if (held) out.center = weighted_objectives(probe.evaluate(eef), weights);
  auto at = [&](const Vec6& d) {
    const Pose x = eef.moved_by(d);
    return weighted_objectives(held ? probe.evaluate_held(x) : probe.evaluate(x), weights);
  };
  for (int i = 0; i < 6; ++i) {
    const double step = i < 3 ? translation_step : rotation_step;
    const Vec8 plus = at(axis_increment(i, step)), minus = at(axis_increment(i, -step));
    out.J.col(i) = (plus - minus) / (2.0 * step);
    if (!held) out.center += plus + minus;
  }
  if (!held) out.center /= 12.0;
  if (!out.J.allFinite()) throw NumericalError("iso-constraint: non-finite Jacobian");
  return out;
}

}  // namespace needlesteer::control
