// The Coulomb friction lock and its fix (docs/results/2026-12-22-coulomb-lock.md): gel_straight's
// trial 104 under obj-constraint with the weights that stalled it (theta1 0.01, rcm 0.05) and
// rigid lateral rows. With shaft points every 10 mm in the 960-tet gel (19 mm elements: the
// old coupling, spacing_elements 0) the newest points' lateral forces alternate in sign and
// grow to newtons, their Coulomb bounds hold the shaft, the needle drags the gel and ends
// millimetres off, and the stall detector flags it; with the points one element size apart (the
// default) the forces stay at the tissue's tenths of a newton and the trial ends on target. Also
// the stall detector on real trials that do not stall: the settle second, and a tip that waits
// ahead of its target (docs/results/2026-12-25-stall-detector.md).
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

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
  std::string first_stall;   // the detector's text at its first flag
  double stalled_at = -1.0;  // s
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
    if (std::string why; !r.stalled && run.stalled(&why)) {
      r.stalled = true;
      r.first_stall = why;
      r.stalled_at = run.time();
    }
  }
  r.end_error = run.objectives().e_p.norm();
  return r;
}

TEST(CoulombLock, PointsDenserThanTheMeshLockAndOneElementApartDoNot) {
  const LockRun dense = run_trial_104(0.0);
  EXPECT_GT(dense.max_lateral, 5.0);  // measured 13.6 N
  EXPECT_GT(dense.end_error, 2e-3);   // measured 6.3 mm
  EXPECT_GT(dense.capped_steps, 0);   // measured 17 steps
  // The needle drags the gel 20 mm along (the tip's depth holds at 92.2-92.5 mm from 46 s on while
  // the base goes on at 5 mm/s): a stall, though the needle still slides through the dragged entry
  // (the old detector, against the puncture point, never fired).
  EXPECT_TRUE(dense.stalled);
  EXPECT_NEAR(dense.stalled_at, 46.68, 0.5);
  EXPECT_NE(dense.first_stall.find("the tip cut 0."), std::string::npos) << dense.first_stall;
  const LockRun spaced = run_trial_104(1.0);
  EXPECT_LT(spaced.max_lateral, 0.3);  // measured 0.17 N
  EXPECT_LT(spaced.end_error, 1e-4);   // measured 0.026 mm
  EXPECT_EQ(spaced.capped_steps, 0);
  EXPECT_FALSE(spaced.stalled);
}

// steerability_gel's iso-constraint at 2 1/m in 15 kPa, trial 10: the virtual target stops at the
// arc's end at 50 s with the tip beside it; in the settle second the controller still moves the
// base toward it. The detector against the puncture point counted that second as insertion and
// stored the trial as stalled at 50.96 s (docs/results/2026-12-25-mismatch-steerability.md). On
// today's measures that second does not meet the condition even without the settle rule (the
// base's reach grows 0.46 mm over the second to 50.52 s while the tip cuts 0.98 mm): the trial
// stays as the settle time's regression case, and its stall measures are checked here as well.
TEST(StallDetector, TheSettleSecondAfterTheTargetStoppedIsNotAStall) {
  const Study s = load_study(kSource / "studies" / "steerability_gel.yaml");
  const auto v =
      std::find_if(s.variants.begin(), s.variants.end(), [](const VariantSpec& x) { return x.name == "iso-k2-E15"; });
  ASSERT_NE(v, s.variants.end());
  const control::InsertionModel model(v->config, (kSource / "studies").string());
  control::InsertionRun run(model, 10, trial_seed(s.seed, 10));
  // The detector's measures, per punctured step: the base's reach (its farthest position along
  // its axis beyond the entry point) and the tip's cut depth.
  std::vector<double> reach, cut;
  double settle_reach = 0.0, settle_cut = 0.0;  // over the second to 50.52 s
  std::string stall;
  while (!run.finished()) {
    run.step();
    if (stall.empty()) run.stalled(&stall);
    if (!run.state().punctured) continue;
    const Pose base = run.robot().actual_pose();
    const double here = (base.p - run.entry_point()).dot(base.R.col(0));
    reach.push_back(reach.empty() ? here : std::max(reach.back(), here));
    cut.push_back(run.depth());
    if (std::abs(run.time() - 50.52) < 1e-9) {  // 1 s = 50 steps
      settle_reach = reach.back() - reach[reach.size() - 51];
      settle_cut = cut.back() - cut[cut.size() - 51];
    }
  }
  std::string why;
  ASSERT_TRUE(run.finished(&why));
  EXPECT_EQ(why, "virtual target at the end for the settle time");
  EXPECT_NEAR(settle_reach, 0.46e-3, 0.05e-3);
  EXPECT_NEAR(settle_cut, 0.98e-3, 0.05e-3);
  EXPECT_EQ(stall, "") << "the settle second was counted as insertion";
}

// liver_respiration's iso-constraint trial 10: the tip punches through the skin at 0.7 s to 3.8 mm,
// ahead of its virtual target (2 mm/s), and holds its depth while the target catches up; over
// the second to 1.96 s the base came 0.81 mm closer to the puncture point (the wall breathes
// towards it), the tip 0.15 mm. The old detector stored that as a stall
// (docs/results/2026-12-25-liver-stalls-run-through.md); a tip ahead of its target is waiting.
TEST(StallDetector, ATipAheadOfItsTargetWaitsAndDoesNotStall) {
  const Study s = load_study(kSource / "studies" / "liver_respiration.yaml");
  const auto v = std::find_if(s.variants.begin(), s.variants.end(),
                              [](const VariantSpec& x) { return x.name == "iso-constraint"; });
  ASSERT_NE(v, s.variants.end());
  const control::InsertionModel model(v->config, (kSource / "studies").string());
  control::InsertionRun run(model, 10, trial_seed(s.seed, 10));
  std::string why;
  double ahead_at = -1.0;  // s: a time in the second to 1.96 s with the tip ahead of its target
  while (run.time() < 3.0 - 1e-9 && why.empty()) {
    run.step();
    run.stalled(&why);
    const double target_depth = 2e-3 * run.time();  // the virtual target's abscissa (2 mm/s)
    if (run.time() > 0.96 && run.time() < 1.96 && run.depth() > target_depth + 1e-3) ahead_at = run.time();
  }
  EXPECT_GT(ahead_at, 0.0) << "the tip was not ahead of its target in the second that ends at 1.96 s";
  EXPECT_EQ(why, "") << "at t = " << run.time() << " s";
}

}  // namespace
}  // namespace needlesteer::study
