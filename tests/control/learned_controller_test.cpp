// The fcn / rfcn controllers: the network's Delta X with the roll held and the speed limits, the
// input built as the dataset's samples are, and a short insertion with a model file.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "control/insertion_trial.hpp"
#include "control/learned_controller.hpp"
#include "control_test_util.hpp"
#include "core/error.hpp"
#include "nn/mlp.hpp"
#include "nn/nn_test_models.hpp"

namespace needlesteer::control {
namespace {

using nn::testing::random_model;

ControlContext context() {
  ControlContext ctx;
  ctx.eef = Pose{Vec3(-0.05, 0.002, -0.001), so3_exp(Vec3(0.02, 0.1, -0.05))};
  ctx.objectives.e_p = Vec3(1e-3, -2e-3, 0.5e-3);
  ctx.objectives.theta1 = 0.03;
  ctx.objectives.theta2 = 0.01;
  ctx.objectives.e_rcm = Vec3(1e-4, 0.0, -2e-4);
  return ctx;
}

TEST(LearnedController, CommandsThePredictionWithTheRollHeldWithinTheSpeedLimits) {
  nn::ModelFile m = random_model(nn::testing::fcn({16, 16}), 3);
  m.output_scaler.mean.setZero();
  m.output_scaler.scale.setConstant(1e-5);  // well inside the limits: 0.1 mm and 4 mrad per period
  ControllerSetup setup;
  LearnedController c("fcn", m, setup);
  const ControlContext ctx = context();
  Eigen::Matrix<double, 14, 1> in;
  in << ctx.eef.to_vector(), ctx.objectives.vector();
  nn::InverseModel net(m);
  const Vec6 raw = net.predict(in);
  const Vec3 axis = ctx.eef.R.col(0);
  ASSERT_GT(std::abs(raw.tail<3>().dot(axis)), 1e-9);  // guard: the network does command a roll
  Vec6 expected = raw;
  expected.tail<3>() -= raw.tail<3>().dot(axis) * axis;
  const Vec6 got = c.command(ctx);
  EXPECT_LT((got - expected).norm(), 1e-15 + 1e-12 * expected.norm());
  EXPECT_NEAR(got.tail<3>().dot(axis), 0.0, 1e-15);

  // Large outputs are clamped to the robot's speeds over one period, directions kept.
  m.output_scaler.scale.setConstant(1.0);
  LearnedController big("fcn", m, setup);
  const Vec6 clamped = big.command(ctx);
  EXPECT_NEAR(clamped.head<3>().norm(), setup.robot.max_linear_speed * setup.dt, 1e-15);
  EXPECT_NEAR(clamped.tail<3>().norm(), setup.robot.max_angular_speed * setup.dt, 1e-15);
}

// What T came from, written out independently of the controller (the test's reference).
nn::SampleGeometry geometry_of(const ControlContext& ctx) {
  nn::SampleGeometry g;
  g.paper << ctx.eef.to_vector(), ctx.objectives.vector();
  g.e_p = ctx.objectives.e_p;
  g.e_rcm = ctx.objectives.e_rcm;
  g.tip_direction = ctx.tip_direction;
  g.aim_direction = ctx.aim_direction;
  g.entry_point = ctx.entry_point;
  g.target_step = ctx.target_step;
  return g;
}

// A layout model's command by hand: its output turned from the EEF frame into the world's, the
// roll about the needle axis removed.
Vec6 expected_command(const nn::ModelFile& m, nn::InputLayout layout, const ControlContext& ctx) {
  const Vec6 local = nn::InverseModel(m).predict(nn::layout_input(layout, geometry_of(ctx)));
  Vec6 expected;
  expected << ctx.eef.R * local.head<3>(), ctx.eef.R * local.tail<3>();
  const Vec3 axis = ctx.eef.R.col(0);
  expected.tail<3>() -= expected.tail<3>().dot(axis) * axis;
  return expected;
}

// A needle-frame model: the input is the layout of what T came from (ctx), the output turns
// from the EEF frame into the world's, then the roll is held as for the paper's layout.
TEST(LearnedController, NeedleFrameModelSeesTheGeometryAndCommandsInTheEefFrame) {
  nn::ModelFile m = random_model(nn::testing::fcn({16, 16}), 4, nn::InputLayout::kNeedleFrame);
  m.output_scaler.mean.setZero();
  m.output_scaler.scale.setConstant(1e-5);
  LearnedController c("fcn", m, ControllerSetup{});
  ControlContext ctx = context();
  ctx.tip_direction = Vec3(0.99, 0.1, -0.05).normalized();
  ctx.aim_direction = Vec3(0.98, -0.1, 0.1).normalized();
  ctx.entry_point = Vec3(0.0, 1e-3, -2e-3);
  const Vec6 expected = expected_command(m, nn::InputLayout::kNeedleFrame, ctx);
  const Vec6 local = nn::InverseModel(m).predict(nn::layout_input(nn::InputLayout::kNeedleFrame, geometry_of(ctx)));
  const Vec6 got = c.command(ctx);
  EXPECT_LT((got - expected).norm(), 1e-15 + 1e-12 * expected.norm());
  EXPECT_GT((got.head<3>() - local.head<3>()).norm(), 1e-3 * local.head<3>().norm());  // guard: the frame matters
  // The geometry is an input: another aim, another command.
  ctx.aim_direction = Vec3(0.98, 0.1, -0.1).normalized();
  EXPECT_GT((c.command(ctx) - got).norm(), 1e-9);
}

// A needle-frame-ref model also sees the target's step over the period (ctx.target_step): a
// stopped target and a sliding one give different commands in the same state.
TEST(LearnedController, NeedleFrameRefModelSeesTheTargetStep) {
  nn::ModelFile m = random_model(nn::testing::fcn({16, 16}), 6, nn::InputLayout::kNeedleFrameRef);
  m.input_scaler.mean.tail<3>().setZero();
  m.input_scaler.scale.tail<3>().setConstant(4e-5);  // the step's scale, as a scaler fitted on data has it
  m.output_scaler.mean.setZero();
  m.output_scaler.scale.setConstant(1e-5);
  LearnedController c("fcn", m, ControllerSetup{});
  ControlContext ctx = context();
  ctx.target_step = Vec3(4e-5, 0.0, 0.0);
  const Vec6 expected = expected_command(m, nn::InputLayout::kNeedleFrameRef, ctx);
  const Vec6 sliding = c.command(ctx);
  EXPECT_LT((sliding - expected).norm(), 1e-15 + 1e-12 * expected.norm());
  ctx.target_step.setZero();
  EXPECT_GT((c.command(ctx) - sliding).norm(), 1e-9);
}

TEST(LearnedController, RefusesAModelOfTheOtherArchitecture) {
  const nn::ModelFile m = random_model(nn::testing::rfcn(8, 2), 5);
  EXPECT_THROW(LearnedController("fcn", m, ControllerSetup{}), InputError);
  EXPECT_NO_THROW(LearnedController("rfcn", m, ControllerSetup{}));
}

class LearnedInsertion : public nn::testing::ScratchDir {};

TEST_F(LearnedInsertion, RunsAShortInsertionFromAModelFileAndRefusesBadOnes) {
  TrialConfig c = needlesteer::testing::coarse_gel_trial(0.005, 0.0, "fcn");
  c.controller.model = "missing.nsmodel";
  try {
    InsertionModel bad(c, dir_.string());
    ADD_FAILURE() << "a missing model file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.nsmodel"), std::string::npos) << e.what();
  }
  nn::ModelFile m = random_model(nn::testing::fcn({16, 16}), 9);
  // Outputs centred on the open-loop push (2 mm/s along x: 0.04 mm per period), small spread.
  m.output_scaler.mean << 4e-5, 0, 0, 0, 0, 0;
  m.output_scaler.scale.setConstant(1e-6);
  nn::write_model_file(dir_ / "m.nsmodel", m);
  c.controller.model = "m.nsmodel";
  c.controller.kind = "rfcn";
  EXPECT_THROW(InsertionModel(c, dir_.string()), InputError);
  c.controller.kind = "fcn";
  const TrialResult r = needlesteer::testing::run_trial_program(c, 0, 1, dir_.string());
  ASSERT_EQ(r.status, TrialStatus::kDone) << r.reason;
  ASSERT_FALSE(r.steps.empty());
  EXPECT_GT(r.steps.back().depth, 0.002);  // the network's pushes inserted the needle
  for (const StepSample& s : r.steps) EXPECT_GT(s.inv_ms, 0.0);

  // A needle-frame model pushing along its own axis (local a) inserts too; the samples it records
  // carry the geometry its input came from: theta_1 is the angle between t and o, the entry
  // point is the static gel's.
  nn::ModelFile local = random_model(nn::testing::fcn({16, 16}), 10, nn::InputLayout::kNeedleFrame);
  local.output_scaler.mean << 4e-5, 0, 0, 0, 0, 0;
  local.output_scaler.scale.setConstant(1e-6);
  nn::write_model_file(dir_ / "local.nsmodel", local);
  c.controller.model = "local.nsmodel";
  c.dataset.record = true;
  const TrialResult rl = needlesteer::testing::run_trial_program(c, 0, 1, dir_.string());
  ASSERT_EQ(rl.status, TrialStatus::kDone) << rl.reason;
  EXPECT_GT(rl.steps.back().depth, 0.002);
  ASSERT_FALSE(rl.samples.empty());
  for (const LearningSample& x : rl.samples) {
    EXPECT_NEAR(x.tip_direction.norm(), 1.0, 1e-12);
    EXPECT_NEAR(x.aim_direction.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::acos(std::clamp(x.tip_direction.dot(x.aim_direction), -1.0, 1.0)), x.input[9], 1e-7) << x.step;
    EXPECT_LT(x.entry_point.norm(), 1e-12);
  }
}

}  // namespace
}  // namespace needlesteer::control
