#pragma once
#include "test_namespaces.hpp"
// Helpers for the store tests: scratch directories and a deterministic synthetic trial.
#include "core/rng.hpp"
#include "core/trial.hpp"
#include "scratch_dir.hpp"

namespace needlesteer::testing {

/// A plausible trial result whose numbers depend only on `seed`.
inline TrialResult synthetic_result(std::uint64_t seed, int n_steps, TrialStatus status = TrialStatus::kDone) {
  Rng rng(seed);
  TrialResult r;
  r.status = status;
  r.target = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
  r.n_steps = n_steps;
  for (int i = 0; i < n_steps; ++i) {
    StepSample s;
    s.step = i;
    s.t = 0.02 * i;
    s.tip = Vec3(rng.normal(), rng.normal(), rng.normal());
    s.target = r.target;
    s.tip_error = 1e-3 * (1.0 + rng.uniform());
    s.theta1 = rng.uniform();
    s.theta2 = rng.uniform();
    s.rcm_error = 1e-4 * rng.uniform();
    s.depth = 1e-3 * i;
    s.cmd_pose.setConstant(rng.uniform());
    s.eef_pose.setConstant(rng.uniform());
    s.delta_x.setConstant(rng.uniform());
    s.mm_ms = 1.0;
    s.n_constraints = i;
    s.solver_iterations = 3;
    r.steps.push_back(s);
  }
  NeedleShape shape;
  shape.step = n_steps - 1;
  shape.t = 0.02 * (n_steps - 1);
  shape.nodes = {Vec3(0, 0, 0), Vec3(0.5, 0.25, -1.0)};
  r.shapes.push_back(shape);
  return r;
}

}  // namespace needlesteer::testing
