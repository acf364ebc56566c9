// The Coulomb friction lock and its fix (docs/results/2026-12-22-coulomb-lock.md): gel_straight's
// trial 104 under obj-constraint with the weights that stalled it (theta1 0.01, rcm 0.05) and
// rigid lateral rows. With shaft points every 10 mm in the 960-tet gel (19 mm elements: the
// old coupling, spacing_elements 0) the newest points' lateral forces alternate in sign and
// grow to newtons, their Coulomb bounds hold the shaft, the needle drags the gel and ends
// millimetres off; with the points one element size apart (the default) the forces stay at
// the tissue's tenths of a newton and the trial ends on target. Also the stall detector on real
// trials: a true stall (the liver's wall) and the settle second that is none.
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

// steerability_gel's iso-constraint at 2 1/m in 15 kPa, trial 10: the virtual target stops at the
// arc's end at 50 s with the tip 99.7 mm deep beside it; in the settle second the controller still
// moves the base 0.53 mm toward it while the tip advances 0.09 mm. The stall detector counted that
// second as insertion and stored the trial as stalled at 50.96 s
// (docs/results/2026-12-25-mismatch-steerability.md); the settle time is not insertion.
TEST(StallDetector, TheSettleSecondAfterTheTargetStoppedIsNotAStall) {
  const Study s = load_study(kSource / "studies" / "steerability_gel.yaml");
  const auto v =
      std::find_if(s.variants.begin(), s.variants.end(), [](const VariantSpec& x) { return x.name == "iso-k2-E15"; });
  ASSERT_NE(v, s.variants.end());
  const control::InsertionModel model(v->config, (kSource / "studies").string());
  control::InsertionRun run(model, 10, trial_seed(s.seed, 10));
  // The base's position along its axis relative to the puncture point, as the detector sees it.
  const auto base_from_entry = [&] {
    const auto& tets = model.sim_model()->tissue().mesh().tets;
    const Pose base = run.robot().actual_pose();
    return (base.p - run.state().shaft_points.front().at.point(tets, run.state().tissue.x)).dot(base.R.col(0));
  };
  std::vector<double> base;     // per step
  double settle_advance = 0.0;  // the base's largest advance over a second that ends settling
  std::string stall;
  while (!run.finished()) {
    run.step();
    if (stall.empty()) run.stalled(&stall);
    if (!run.state().punctured) continue;
    base.push_back(base_from_entry());
    if (run.time() > 50.0 + 1e-9 && base.size() > 50)  // the arc's 100 mm end at 2 mm/s; 1 s = 50 steps
      settle_advance = std::max(settle_advance, base.back() - base[base.size() - 51]);
  }
  std::string why;
  ASSERT_TRUE(run.finished(&why));
  EXPECT_EQ(why, "virtual target at the end for the settle time");
  EXPECT_GT(settle_advance, 3e-4);  // 0.52 mm: the old detector's stall
  EXPECT_EQ(stall, "") << "the settle second was counted as insertion";
}

// The detector's true case: liver_respiration's iso-constraint trial 10 tents the abdominal wall
// (the base advances 0.81 mm over the second to 1.96 s, the tip 0.15 mm, 3.7 mm deep), which the
// study stores as stalled (docs/results/2026-12-25-liver-stalls-run-through.md).
TEST(StallDetector, TheWallThatTentsUnderIsoConstraintIsAStall) {
  const Study s = load_study(kSource / "studies" / "liver_respiration.yaml");
  const auto v = std::find_if(s.variants.begin(), s.variants.end(),
                              [](const VariantSpec& x) { return x.name == "iso-constraint"; });
  ASSERT_NE(v, s.variants.end());
  const control::InsertionModel model(v->config, (kSource / "studies").string());
  control::InsertionRun run(model, 10, trial_seed(s.seed, 10));
  std::string why;
  while (!run.finished() && run.time() < 3.0 && !run.stalled(&why)) run.step();
  EXPECT_NE(why.find("stalled: over 1.00 s"), std::string::npos) << "no stall by t = " << run.time() << " s";
  EXPECT_NEAR(run.time(), 1.96, 0.2);
}

}  // namespace
}  // namespace needlesteer::study
