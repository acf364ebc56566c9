#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "control/insertion_trial.hpp"
#include "control/state_vtu.hpp"
#include "control_test_util.hpp"

namespace needlesteer::control {
namespace {

// The default gel on a coarser mesh, a straight trajectory along the entry axis (max_angle 0).
TrialConfig straight_config(double length) {
  TrialConfig c = testing::coarse_gel_trial(length, 0.0);
  c.record.shape_every = 10;
  return c;
}

// On the symmetric gel (clamp x+, as the straight tests below) the exact end state is known:
// the tip on the axis at the path's end. (With the default bottom clamp y-, which is not
// symmetric about the axis, 0.21 mm remain: the dented tissue carries the target 0.13 mm up and
// the tip runs 0.08 mm down; no requirement bounds that.)
TEST(InsertionTrial, ShortStraightInsertionEndsDoneWithSensibleRecords) {
  TrialConfig c = straight_config(0.01);
  c.tissue.clamp = "x+";
  const TrialResult r = testing::run_trial_program(c, 0, 42);
  ASSERT_EQ(r.status, TrialStatus::kDone) << r.reason;
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.back().step, r.n_steps - 1);  // the last step is kept
  EXPECT_NEAR((r.target - Vec3(0.01, 0, 0)).norm(), 0.0, 1e-12);
  const StepSample& last = r.steps.back();
  // The trial's done rule: the tip's abscissa along the path, which stops at the path's end,
  // reached the trajectory length (not the settle time after the target's end, nor the step
  // cap, which leave it short: the tip lags the target by 0.7-0.85 mm while inserting; a cap of
  // 200 steps ends 2.6 mm short and fails).
  EXPECT_NEAR(last.depth, c.trajectory.length, 1e-12);
  EXPECT_NEAR(last.t, r.n_steps * c.simulation.dt, 1e-12);
  // The end error the requirements allow: issue 3's 0.01 mm off the axis, plus at most one
  // step's advance past the end (the run stops at the first step at the end: 2 mm/s x 20 ms =
  // 0.04 mm). Measured 7.4e-7 m. The Kuhn split (0.22 mm) or the y- clamp (0.21 mm) fail it.
  EXPECT_LT(last.tip_error, 1e-5 + c.trajectory.target_speed * c.simulation.dt);
  // The tip's direction stays on the axis: issue 3's 0.01 mm over the 10 mm inserted. Measured
  // 8e-17 rad; the Kuhn split (6.7e-3 rad) or the y- clamp (3.7e-3 rad, the tip tilts at the
  // puncture) fail it.
  EXPECT_LT(last.theta1, 1e-5 / c.trajectory.length);
  EXPECT_TRUE(std::isnan(last.joints[0]));  // the ideal robot has no joints
  EXPECT_GT(last.n_constraints, 0);
  EXPECT_FALSE(r.shapes.empty());
  EXPECT_EQ(static_cast<int>(r.shapes.back().nodes.size()), c.needle.nodes);
  // The base was pushed along x at the target speed (ideal robot): 2 mm/s.
  EXPECT_NEAR(last.eef_pose[0] - r.steps.front().eef_pose[0], (last.t - r.steps.front().t) * 2e-3, 1e-9);
}

// dataset.record: one learning sample per dataset.every-th step, holding what the controller saw
// at the start of the step (the EEF pose where the previous step left it, T of that state with
// the controller's aim) and the Delta X it returned.
TEST(InsertionTrial, DatasetSamplesHoldTheControllersInputAndOutput) {
  TrialConfig c = straight_config(0.01);
  c.controller.kind = "obj-constraint";
  c.controller.look_ahead = 0.0;  // the controller's theta_1 is then the stored one
  c.record.every = 1;
  c.dataset.record = true;
  c.dataset.every = 3;
  const TrialResult r = testing::run_trial_program(c, 0, 42);
  ASSERT_EQ(r.status, TrialStatus::kDone) << r.reason;
  ASSERT_EQ(static_cast<int>(r.samples.size()), (r.n_steps + 2) / 3);
  ASSERT_EQ(static_cast<int>(r.steps.size()), r.n_steps);
  double moved = 0.0;
  for (const LearningSample& x : r.samples) {
    ASSERT_EQ(x.step % 3, 0);
    const StepSample& now = r.steps[static_cast<size_t>(x.step)];
    EXPECT_EQ((x.output - now.delta_x).norm(), 0.0) << x.step;
    moved = std::max(moved, x.output.head<3>().norm());
    if (x.step == 0) continue;
    const StepSample& before = r.steps[static_cast<size_t>(x.step - 1)];
    EXPECT_LT((x.input.head<6>() - before.eef_pose).norm(), 1e-12) << x.step;
    // e_p = target - tip, the stored state at the end of the step before.
    EXPECT_LT((x.input.segment<3>(6) - (before.target - before.tip)).norm(), 1e-12) << x.step;
    EXPECT_NEAR(x.input[9], before.theta1, 1e-12) << x.step;
    EXPECT_NEAR(x.input[10], before.theta2, 1e-12) << x.step;
    EXPECT_NEAR(x.input.tail<3>().norm(), before.rcm_error, 1e-12) << x.step;
  }
  EXPECT_GT(moved, 1e-5);  // guard: the controller commanded motion

  // The target step: the virtual target's advance over the period (along x here), on the path
  // carried by the tissue as it is at the step's start (strain: within 5%); zero once the
  // target has stopped at the path's end. Open loop, whose tip lags the target by 0.7-0.85 mm,
  // runs on after the target stops, so there are such steps.
  c.controller.kind = "open-loop";
  c.dataset.every = 1;
  const TrialResult lag = testing::run_trial_program(c, 0, 42);
  ASSERT_EQ(lag.status, TrialStatus::kDone) << lag.reason;
  const double v = c.trajectory.target_speed, h = c.simulation.dt, L = c.trajectory.length;
  int moving = 0, stopped = 0;
  for (const LearningSample& x : lag.samples) {
    const double t = x.step * h;
    const double ds = std::min(v * (t + h), L) - std::min(v * t, L);
    EXPECT_NEAR(x.target_step.x(), ds, 0.05 * ds + 1e-15) << x.step;
    EXPECT_LT(x.target_step.tail<2>().norm(), 0.05 * v * h) << x.step;
    if (ds > 0.5 * v * h) ++moving;
    if (ds == 0.0) {
      EXPECT_EQ(x.target_step, Vec3::Zero()) << x.step;
      ++stopped;
    }
  }
  EXPECT_GT(moving, 10);
  EXPECT_GT(stopped, 2);
}

// The controllers' theta_1 reference (controller.look_ahead): the direction from the tip to the
// path point look_ahead beyond the tip's closest path point; the stored theta_1 keeps the
// tangent. The entry-point reference is the rest entry point carried by the clamp's motion.
TEST(InsertionTrial, ControlAimsAtThePathAheadRecordKeepsTheTangent) {
  TrialConfig c = straight_config(0.05);
  c.controller.look_ahead = 0.02;
  const InsertionModel model(c);
  const InsertionRun run(model, 0, 7);
  SimState s = run.state();
  const Vec3 t = run.references(s, 0.0).target_tangent.normalized();
  ASSERT_LT((t - Vec3::UnitX()).norm(), 1e-9);  // guard: the path runs along x (max_angle 0)
  const double before = -s.needle.tip().x();    // the tip starts tip_offset before the entry
  const Vec3 offset(0.0, 1e-3, 0.0);
  for (Vec3& x : s.needle.x) x += offset;  // 1 mm off the path, still before the entry
  const Vec3 record = run.references(s, 0.0, InsertionRun::Aim::kRecord).target_tangent.normalized();
  const Vec3 control = run.references(s, 0.0, InsertionRun::Aim::kControl).target_tangent.normalized();
  EXPECT_LT((record - t).norm(), 1e-9);
  // Before the entry the closest path abscissa is clamped to 0: aim at the path point at 20 mm.
  const Vec3 expected = Vec3(0.02 + before, -1e-3, 0.0).normalized();
  EXPECT_LT((control - expected).norm(), 1e-9);
  EXPECT_NEAR(run.objectives_of(s, 0.0).theta1, 0.0, 1e-9);  // the stored theta_1: tip along the tangent
  EXPECT_NEAR(run.objectives_of(s, 0.0, InsertionRun::Aim::kControl).theta1, std::atan(1e-3 / (0.02 + before)), 1e-9);
  c.controller.look_ahead = 0.0;  // 0: the tangent for the controllers too
  const InsertionModel plain(c);
  const InsertionRun plain_run(plain, 0, 7);
  EXPECT_LT((plain_run.references(s, 0.0, InsertionRun::Aim::kControl).target_tangent.normalized() - t).norm(), 1e-9);
  EXPECT_LT((run.references(s, 0.0).entry_point - Vec3::Zero()).norm(), 1e-12);  // static gel: the rest entry
}

// A reference ahead of the state's time carries the target with the tissue's prescribed motion
// (the clamp's sine here): the controllers' feed-forward (ctx.next, ctx.target_step) aims where
// the moving gel takes the target over the period, not where it was. At the state's own time
// nothing is added: the tissue there is where the state has it.
TEST(InsertionTrial, AReferenceAheadRidesTheTissuesPrescribedMotion) {
  TrialConfig c = straight_config(0.05);
  c.tissue.motion.waveform = "sine";
  c.tissue.motion.amplitude = 2e-3;
  c.tissue.motion.period = 4.0;
  c.tissue.motion.direction = Vec3::UnitZ();
  const InsertionModel model(c);
  const InsertionRun run(model, 0, 7);
  SimState s = run.state();
  ASSERT_EQ(s.t, 0.0);
  const double v = c.trajectory.target_speed, ahead = 0.5;
  const Vec3 at0 = run.references(s, 0.0).target;
  const Vec3 advance(v * ahead, 0.0, 0.0);  // the path along x in the tissue at rest
  const Vec3 moved(0.0, 0.0, 2e-3 * std::sin(2.0 * M_PI * ahead / 4.0));
  EXPECT_LT((run.references(s, ahead).target - (at0 + advance + moved)).norm(), 1e-12);
  EXPECT_LT((run.references(s, ahead).entry_point - moved).norm(), 1e-12);  // the entry rides it too
  s.t = ahead;  // the same tissue taken as the state at 0.5 s: no carry
  const Vec3 own = run.references(s, ahead).target;
  EXPECT_LT((own - (at0 + advance)).norm(), 1e-12);
  // Nor for a last-bit difference (state.t is a sum of steps, the caller's t a product): the
  // target's z is 0 here, so any carry would show.
  s.t = std::nextafter(ahead, 1.0);
  EXPECT_EQ(run.references(s, ahead).target, own);
  // In a run, the recorded step is the path's advance plus the clamp's motion over the period.
  c.controller.kind = "open-loop";
  c.trajectory.length = 0.01;
  c.dataset.record = true;
  const TrialResult r = testing::run_trial_program(c, 0, 42);
  ASSERT_EQ(r.status, TrialStatus::kDone) << r.reason;
  const double h = c.simulation.dt;
  double largest = 0.0;
  for (const LearningSample& x : r.samples) {
    const double t = x.step * h;
    const double dz = 2e-3 * (std::sin(2.0 * M_PI * (t + h) / 4.0) - std::sin(2.0 * M_PI * t / 4.0));
    // The path in the moving, strained gel bends a little: within 5% of the step.
    EXPECT_NEAR(x.target_step.z(), dz, 0.05 * (v * h + std::abs(dz))) << x.step;
    largest = std::max(largest, std::abs(dz));
  }
  EXPECT_GT(largest, v * h);  // guard: the gel's motion over a period is larger than the advance
}

TEST(InsertionTrial, StopFlagInterrupts) {
  auto program = make_trial_program(straight_config(0.01));
  StopFlag stop{true};
  const TrialResult r = program->run(0, 1, stop);
  EXPECT_EQ(r.status, TrialStatus::kInterrupted);
  EXPECT_EQ(r.n_steps, 0);
}

TEST(InsertionTrial, NaNProducingConfigDivergesInsteadOfCrashing) {
  TrialConfig c = straight_config(0.01);
  c.simulation.gravity = Vec3(kNaN, 0, 0);  // poisons the first free motion
  const TrialResult r = testing::run_trial_program(c, 0, 1);
  EXPECT_EQ(r.status, TrialStatus::kDiverged);
  EXPECT_FALSE(r.reason.empty());
}

TEST(InsertionTrial, StraightOpenLoopStaysStraightWithPointsEvery10mmAndGrowingForce) {
  TrialConfig c = straight_config(0.035);
  c.tissue.clamp = "x+";  // symmetric about the axis (the bottom clamp y- is not)
  // Every 10 mm even in this 19 mm mesh: the fixed spacing's bookkeeping (a straight, symmetric
  // insertion has no lateral forces to lock; tests/sim has the spacing of one element size).
  c.insertion.spacing_elements = 0.0;
  const InsertionModel model(c);
  InsertionRun run(model, 0, 7);
  double max_lateral = 0.0, force_at_15 = kNaN, force_at_32 = kNaN;
  while (!run.finished()) {
    const StepSample s = run.step();
    max_lateral = std::max(max_lateral, std::hypot(s.tip.y(), s.tip.z()));
    const double fx = -s.base_force.x();
    if (std::isnan(force_at_15) && s.depth >= 0.015) force_at_15 = fx;
    if (std::isnan(force_at_32) && s.depth >= 0.032) force_at_32 = fx;
  }
  // Issue 3's specification: < 0.01 mm. The mesh (mirrored split, 4 x 4 cells across) and the
  // x+ clamp are mirror symmetric about both planes through the axis, so the exact answer has no
  // lateral motion at all.
  EXPECT_LT(max_lateral, 1e-5);  // measured 1.4e-17 m; the Kuhn split gives 0.11 mm
  // Shaft points: the entry point, then one every 10 mm of depth.
  const auto& pts = run.state().shaft_points;
  ASSERT_GE(pts.size(), 3u);
  for (size_t i = 1; i < pts.size(); ++i)
    EXPECT_NEAR(pts[i].created_at_depth - pts[i - 1].created_at_depth, c.insertion.constraint_spacing, 2.5e-3);
  // Friction grows with the inserted length: while the needle slides the axial force is the
  // cutting force plus shaft_grip x spacing per shaft point (lateral forces 0 by symmetry):
  // 2 points at 15 mm, 4 at 32 mm (measured to 1e-16 N).
  const double grip = c.insertion.shaft_grip * c.insertion.constraint_spacing;
  EXPECT_NEAR(force_at_15, c.insertion.cutting_force + 2 * grip, 1e-12);
  EXPECT_NEAR(force_at_32, c.insertion.cutting_force + 4 * grip, 1e-12);
}

// Through a skin (tissue.skin): the trajectory starts on the skin, the needle punctures it,
// crosses the gap and punctures the gel; the stored depth is along the path from the skin.
TEST(InsertionTrial, StraightOpenLoopThroughTheSkinEndsDoneInTheGel) {
  TrialConfig c = straight_config(0.025);
  c.tissue.clamp = "x+";  // symmetric about the axis (the bottom clamp y- is not)
  c.tissue.skin.thickness = 0.004;
  c.tissue.skin.gap = 0.004;
  c.tissue.skin.cells = 1;
  const InsertionModel model(c);
  ASSERT_EQ(model.sim_model()->tissue().num_bodies(), 2);
  InsertionRun run(model, 0, 7);
  EXPECT_NEAR((run.rest_path().entry() - Vec3(-0.008, 0, 0)).norm(), 0.0, 1e-12);
  double max_lateral = 0.0;
  std::string why;
  while (!run.finished(&why)) {
    const StepSample s = run.step();
    max_lateral = std::max(max_lateral, std::hypot(s.tip.y(), s.tip.z()));
  }
  EXPECT_EQ(why, "inserted the trajectory length");
  EXPECT_EQ(run.state().tip_body, 0);
  int in_skin = 0, in_gel = 0;
  for (const ShaftPoint& p : run.state().shaft_points)
    (model.sim_model()->tissue().body_of_tet(p.at.tet) == 1 ? in_skin : in_gel)++;
  EXPECT_EQ(in_skin, 1);
  EXPECT_GE(in_gel, 2);  // its entry point and the 20 mm one
  EXPECT_LT(max_lateral,
            1e-5);  // measured 1.4e-17 m; the Kuhn split gives 0.11 mm  // skin and gel mirror symmetric about the axis
}

TEST(StateVtu, WritesTheFourFiles) {
  const InsertionModel model(straight_config(0.01));
  InsertionRun run(model, 0, 3);
  for (int i = 0; i < 5; ++i) run.step();
  const auto dir = std::filesystem::path(NEEDLESTEER_BINARY_DIR) / "test_output" / "state_vtu";
  std::filesystem::remove_all(dir);
  const auto files = write_state_vtu(dir, "step5", run);
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) {
    ASSERT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_GT(std::filesystem::file_size(f), 200u) << f;
  }
}

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(StateVtu, TissueFileHoldsEveryBody) {
  TrialConfig c = straight_config(0.02);
  c.tissue.skin.thickness = 0.004;
  c.tissue.skin.cells = 1;
  const InsertionModel model(c);
  InsertionRun run(model, 0, 3);
  run.step();
  const auto dir = std::filesystem::path(NEEDLESTEER_BINARY_DIR) / "test_output" / "state_vtu_skin";
  std::filesystem::remove_all(dir);
  const auto files = write_state_vtu(dir, "step1", run);
  const TissueModel& m = model.sim_model()->tissue();
  const std::string text = file_text(files.at(0));
  EXPECT_NE(text.find("NumberOfPoints=\"" + std::to_string(m.num_nodes()) + "\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfCells=\"" + std::to_string(m.num_tets()) + "\""), std::string::npos);
  EXPECT_EQ(m.first_tet(2) - m.first_tet(1), 6 * 4 * 4);  // the skin's tets are among them
}

}  // namespace
}  // namespace needlesteer::control
