#pragma once
// The state of a trial's step series when the depth first reaches a given depth: what the mesh
// convergence check measures, from a run in memory (study/verification_convergence.hpp) and from
// the stored steps (report/fig_convergence.hpp), so both read the same definition.
#include <algorithm>
#include <vector>

#include "core/trial.hpp"

namespace needlesteer {

/// The base force's averaging window (s): the last 10 mm of insertion at the 2 mm/s target speed.
/// iso-constraint's stick/slip decisions flip from step to step and its closed loop carries
/// round-off into its lateral push: over 0.5 s a change of round-off moved its force by up to 3%
/// and its two finest meshes differed by 7% at 10 cm; over 5 s, by 0.2% and at most 4.1%
/// (docs/results/2026-12-25-convergence-force-window.md).
inline constexpr double kDepthForceWindow = 5.0;

struct DepthMeasurement {
  int step = -1;                    // -1: the depth was never reached
  Vec3 tip = Vec3::Constant(kNaN);  // world (m)
  double force = kNaN;              // mean |base force| over the window ending at `step` (N)
};

/// Measures `steps` (a trial's step series, in order; decimated series work, the window is in
/// time): the first step with depth >= `depth`, and the mean |base_force| over the steps with
/// t in (t_step - window, t_step]. Pure.
inline DepthMeasurement measure_at_depth(const std::vector<StepSample>& steps, double depth,
                                         double window = kDepthForceWindow) {
  DepthMeasurement m;
  const auto at = std::find_if(steps.begin(), steps.end(), [&](const StepSample& s) { return s.depth >= depth; });
  if (at == steps.end()) return m;
  m.step = at->step;
  m.tip = at->tip;
  double sum = 0.0;
  int n = 0;
  for (auto it = steps.begin(); it != at + 1; ++it)
    if (at->t - it->t < window - 1e-9) {
      sum += it->base_force.norm();
      ++n;
    }
  m.force = sum / n;  // n >= 1: the step itself
  return m;
}

}  // namespace needlesteer
