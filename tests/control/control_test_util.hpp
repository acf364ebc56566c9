#pragma once
#include "test_namespaces.hpp"
// Set-up shared by the control tests: a trial on a coarse default gel, and running one trial of it.
#include <cstdint>
#include <string>

#include "control/insertion_trial.hpp"

namespace needlesteer::testing {

/// The default gel on a coarse 6 x 4 x 4 mesh (seconds a trial) and a straight trajectory of
/// `length` (m) up to `max_angle` (rad) off the entry axis, steered by `controller`.
inline TrialConfig coarse_gel_trial(double length, double max_angle, const std::string& controller = "open-loop") {
  TrialConfig c;
  c.tissue.mesh.cells_x = 6;
  c.tissue.mesh.cells_y = 4;
  c.tissue.mesh.cells_z = 4;
  c.trajectory.length = length;
  c.targets.max_angle = max_angle;
  c.controller.kind = controller;
  return c;
}

/// Trial `index` of `c` with `seed`, run through the trial program to its end.
inline TrialResult run_trial_program(const TrialConfig& c, int index, std::uint64_t seed,
                                     const std::string& base_dir = "") {
  const StopFlag stop{false};
  return make_trial_program(c, base_dir)->run(index, seed, stop);
}

}  // namespace needlesteer::testing
