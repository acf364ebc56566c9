// controller.internal_model: the controller's own model of the world (issue 13 part 2). Its state
// is the world's at the start of every step; with the world's parameters it steers exactly as the
// controller on the world's own model; with other parameters it commands other steps while the
// world stays the world.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "control/insertion_trial.hpp"
#include "control/internal_model.hpp"
#include "control_test_util.hpp"
#include "core/error.hpp"

namespace needlesteer::control {
namespace {

// The default gel on a coarse mesh, a 1.5 cm straight trajectory tilted off the entry axis, so the
// controllers must steer (their Jacobians matter).
TrialConfig tilted_config(const std::string& controller) {
  TrialConfig c = testing::coarse_gel_trial(0.015, 0.17, controller);
  c.record.every = 1;
  c.record.shape_every = 0;
  return c;
}

struct Steps {
  std::vector<StepSample> steps;
  std::vector<SimState> world_before;      // the world's state before each step
  std::vector<SimState> controller_after;  // the controller's model state of each step
};

Steps run(const TrialConfig& c, const InsertionModel::Options& options = {}) {
  const InsertionModel model(c, "", options);
  InsertionRun r(model, 3, 42);
  Steps out;
  while (!r.finished()) {
    out.world_before.push_back(r.state());
    out.steps.push_back(r.step());
    if (r.controller_state()) out.controller_after.push_back(*r.controller_state());
  }
  return out;
}

class InternalModel : public ::testing::TestWithParam<const char*> {};

TEST_P(InternalModel, TheWorldsParametersGiveTheWorldsRun) {
  const TrialConfig c = tilted_config(GetParam());
  const Steps plain = run(c);
  const Steps separate = run(c, {.separate_controller_model = true});
  ASSERT_TRUE(plain.controller_after.empty());
  ASSERT_EQ(separate.steps.size(), plain.steps.size());
  ASSERT_GT(plain.steps.size(), 100u);
  for (size_t k = 0; k < plain.steps.size(); ++k) {
    ASSERT_EQ((separate.steps[k].delta_x - plain.steps[k].delta_x).norm(), 0.0) << "step " << k;
    ASSERT_EQ((separate.steps[k].tip - plain.steps[k].tip).norm(), 0.0) << "step " << k;
  }
  EXPECT_GT(plain.steps.back().depth, 0.01);
}

TEST_P(InternalModel, ItsStateIsTheWorldsAtTheStartOfEveryStep) {
  TrialConfig c = tilted_config(GetParam());
  c.controller.internal_model.young_modulus_scale = 2.0;  // another model: the states still agree
  const Steps s = run(c);
  ASSERT_EQ(s.controller_after.size(), s.steps.size());
  for (size_t k = 0; k < s.steps.size(); ++k) {
    const SimState& w = s.world_before[k];
    const SimState& m = s.controller_after[k];
    ASSERT_EQ((m.tissue.x - w.tissue.x).norm(), 0.0) << "step " << k;
    ASSERT_EQ((m.tissue.v - w.tissue.v).norm(), 0.0) << "step " << k;
    ASSERT_EQ(m.needle.x, w.needle.x) << "step " << k;
    ASSERT_EQ(m.shaft_points.size(), w.shaft_points.size()) << "step " << k;
    ASSERT_EQ(m.punctured, w.punctured) << "step " << k;
    ASSERT_EQ(m.depth, w.depth) << "step " << k;
    ASSERT_EQ(m.step, w.step) << "step " << k;
  }
}

TEST_P(InternalModel, AnotherModelCommandsOtherStepsInTheSameWorld) {
  TrialConfig c = tilted_config(GetParam());
  const Steps plain = run(c);
  c.controller.internal_model.young_modulus_scale = 3.0;
  c.controller.internal_model.friction_scale = 0.3;
  const Steps other = run(c);
  // Step 0 differs already: the first command comes from the controller's model (before
  // puncture the contact's response depends on the stiffness it believes).
  const size_t n = std::min(plain.steps.size(), other.steps.size());
  double largest = 0.0;
  for (size_t k = 0; k < n; ++k) largest = std::max(largest, (other.steps[k].delta_x - plain.steps[k].delta_x).norm());
  EXPECT_GT(largest, 1e-6);  // m (per 20 ms step): the commands differ, not only by round-off
  // The world is the world: its model is untouched, the controller's has the believed values.
  const InsertionModel model(c);
  ASSERT_TRUE(model.controller_sim_model());
  EXPECT_EQ(model.sim_model()->tissue().material().young_modulus, c.tissue.material.young_modulus);
  EXPECT_DOUBLE_EQ(model.controller_sim_model()->tissue().material().young_modulus,
                   3.0 * c.tissue.material.young_modulus);
  EXPECT_DOUBLE_EQ(model.controller_sim_model()->insertion().friction_coefficient,
                   0.3 * c.insertion.friction_coefficient);
  EXPECT_DOUBLE_EQ(model.controller_sim_model()->insertion().shaft_grip, 0.3 * c.insertion.shaft_grip);
  EXPECT_EQ(model.sim_model()->insertion().friction_coefficient, c.insertion.friction_coefficient);
}

INSTANTIATE_TEST_SUITE_P(ModelBased, InternalModel, ::testing::Values("iso-constraint", "obj-constraint"));

TEST(InternalModelConfig, ALearnedOrOpenLoopControllerHasNoModelToOverride) {
  TrialConfig c = tilted_config("open-loop");
  c.controller.internal_model.young_modulus_scale = 0.5;
  try {
    const InsertionModel model(c);
    FAIL() << "accepted an internal model for open-loop";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.internal_model"), std::string::npos) << e.what();
  }
  // As the labelling expert of a dataset study the model is used: accepted.
  c.dataset.record = true;
  c.dataset.label_with = "iso-constraint";
  EXPECT_NO_THROW(InsertionModel{c});
}

TEST(InternalModelConfig, BelievedValuesAreTheWorldsTimesTheFactors) {
  TissueConfig world;
  world.material.poisson_ratio = 0.45;
  InternalModelConfig m;
  m.young_modulus_scale = 0.5;
  m.density_scale = 2.0;
  const TissueConfig b = believed_tissue(world, m);
  EXPECT_DOUBLE_EQ(b.material.young_modulus, 0.5 * world.material.young_modulus);
  EXPECT_DOUBLE_EQ(b.skin.material.young_modulus, 0.5 * world.skin.material.young_modulus);
  EXPECT_DOUBLE_EQ(b.material.density, 2.0 * world.material.density);
  EXPECT_EQ(b.material.poisson_ratio, world.material.poisson_ratio);
  m.poisson_ratio_scale = 1.2;  // 0.54: not a material
  EXPECT_THROW(believed_tissue(world, m), InputError);
  InsertionConfig ins;
  ins.viscous_friction = 100.0;
  InternalModelConfig f;
  f.friction_scale = 2.0;
  f.puncture_force_scale = 0.5;
  const InsertionConfig bi = believed_insertion(ins, f);
  EXPECT_DOUBLE_EQ(bi.friction_coefficient, 2.0 * ins.friction_coefficient);
  EXPECT_DOUBLE_EQ(bi.viscous_friction, 200.0);
  EXPECT_DOUBLE_EQ(bi.shaft_grip, 2.0 * ins.shaft_grip);
  EXPECT_DOUBLE_EQ(bi.puncture_force, 0.5 * ins.puncture_force);
  EXPECT_EQ(bi.cutting_force, ins.cutting_force);
}

}  // namespace
}  // namespace needlesteer::control
