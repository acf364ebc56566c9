// The Coulomb friction lock and its fix (docs/results/2026-12-22-coulomb-lock.md): gel_straight's
// trial 104 under obj-constraint with the weights that stalled it (theta1 0.01, rcm 0.05) and
// rigid lateral rows. With shaft points every 10 mm in the 960-tet gel (19 mm elements: the
// old coupling, spacing_elements 0) the newest points' lateral forces alternate in sign and
// grow to newtons, their Coulomb bounds hold the shaft, the needle drags the gel and ends
// millimetres off; with the points one element size apart (the default) the forces stay at
// the tissue's tenths of a newton and the trial ends on target.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <filesystem>
#include <string>

#include "control/insertion_trial.hpp"
#include "study/study.hpp"

namespace needlesteer::study {
namespace {

const std::filesystem::path kSource = NEEDLESTEER_SOURCE_DIR;

struct LockRun {
  double max_lateral = 0.0;  // N: the largest lateral force of any shaft point, any step
  double end_error = 0.0;    // m
  int capped_steps = 0;      // steps whose Gauss-Seidel solve hit its iteration cap
  bool stalled = false;
};

LockRun run_trial_104(double spacing_elements) {
  StudyOverrides o;
  o.set = {"insertion.shaft_lateral_stiffness=0", "controller.weights.theta1=0.01", "controller.weights.rcm=0.05",
           "insertion.spacing_elements=" + std::to_string(spacing_elements)};
  const Study s = load_study(kSource / "studies" / "gel_straight.yaml", o);
  const auto v = std::find_if(s.variants.begin(), s.variants.end(),
                              [](const VariantSpec& x) { return x.name == "obj-constraint"; });
  EXPECT_NE(v, s.variants.end());
  const control::InsertionModel model(v->config, (kSource / "studies").string());
  control::InsertionRun run(model, 104, trial_seed(s.seed, 104));
  LockRun r;
  while (!run.finished()) {
    const StepSample step = run.step();
    r.capped_steps += step.solver_iterations >= v->config.simulation.gs_max_iterations ? 1 : 0;
    for (const ShaftPoint& p : run.state().shaft_points)
      r.max_lateral = std::max(r.max_lateral, p.force.head<2>().norm());
    r.stalled = r.stalled || run.stalled();
  }
  r.end_error = run.objectives().e_p.norm();
  return r;
}

TEST(CoulombLock, PointsDenserThanTheMeshLockAndOneElementApartDoNot) {
  const LockRun dense = run_trial_104(0.0);
  EXPECT_GT(dense.max_lateral, 5.0);  // measured 13.6 N
  EXPECT_GT(dense.end_error, 2e-3);   // measured 6.3 mm
  EXPECT_GT(dense.capped_steps, 0);   // measured 17 steps
  const LockRun spaced = run_trial_104(1.0);
  EXPECT_LT(spaced.max_lateral, 0.3);  // measured 0.17 N
  EXPECT_LT(spaced.end_error, 1e-4);   // measured 0.026 mm
  EXPECT_EQ(spaced.capped_steps, 0);
  EXPECT_FALSE(spaced.stalled);
}

}  // namespace
}  // namespace needlesteer::study
