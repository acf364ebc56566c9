// dataset.label_with (expert relabelling, DAgger): the study's controller drives, another one
// labels every recorded sample with what it would command in the state reached.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <string>

#include "control/insertion_trial.hpp"
#include "control_test_util.hpp"
#include "core/error.hpp"

namespace needlesteer::control {
namespace {

// The default gel on a coarse mesh, a 1 cm straight trajectory tilted 10 degrees off the entry
// axis, so that the open-loop push and the expert's correction differ.
TrialConfig tilted_config() {
  TrialConfig c = testing::coarse_gel_trial(0.01, 0.17);
  c.record.every = 1;
  c.record.shape_every = 0;
  c.dataset.record = true;
  return c;
}

TrialResult run_trial(const TrialConfig& c) {
  TrialResult r = testing::run_trial_program(c, 3, 42);
  EXPECT_EQ(r.status, TrialStatus::kDone) << r.reason;
  return r;
}

TEST(ExpertRelabelling, LabelsAreTheExpertsTheMotionIsTheDriversUnchanged) {
  TrialConfig plain = tilted_config();
  plain.controller.kind = "open-loop";
  TrialConfig relabelled = plain;
  relabelled.dataset.label_with = "iso-constraint";
  TrialConfig expert = plain;
  expert.controller.kind = "iso-constraint";

  const TrialResult p = run_trial(plain), r = run_trial(relabelled), e = run_trial(expert);
  ASSERT_EQ(r.n_steps, p.n_steps);
  ASSERT_EQ(r.samples.size(), r.steps.size());
  ASSERT_GT(r.samples.size(), 10u);
  // The expert's probes finish the prepared step into scratch: the driven insertion is the
  // plain one, to round-off. (Not bit for bit: the plain open-loop step is prepared at the pose
  // the robot reached; with an expert it is prepared before the command and finished there
  // through the base-response columns, the same algebra rounded otherwise: 3e-20 m measured.
  // A probe leaking into the driven state moves the tip by its perturbation, 1e-4 m and more.)
  for (size_t k = 0; k < r.steps.size(); ++k) {
    ASSERT_LT((r.steps[k].tip - p.steps[k].tip).norm(), 1e-15) << k;
    ASSERT_LT((r.steps[k].delta_x - p.steps[k].delta_x).norm(), 1e-15) << k;
  }
  int differ = 0;
  for (const LearningSample& x : r.samples) {
    const StepSample& s = r.steps[static_cast<size_t>(x.step)];
    EXPECT_TRUE(x.relabelled);
    EXPECT_EQ((x.executed - s.delta_x).norm(), 0.0) << x.step;  // what was executed
    differ += (x.output - x.executed).norm() > 0.1 * x.output.norm();
  }
  // The labels are not the driver's commands (open-loop only pushes along its axis; the expert
  // turns the needle towards the tilted target).
  EXPECT_GT(differ, static_cast<int>(r.samples.size()) / 2);
  // At the first step both runs are in the same state: the label is the expert's own command.
  ASSERT_FALSE(e.samples.empty());
  EXPECT_FALSE(e.samples[0].relabelled);
  EXPECT_EQ((r.samples[0].output - e.samples[0].output).norm(), 0.0);
  EXPECT_EQ((r.samples[0].input - e.samples[0].input).norm(), 0.0);
  EXPECT_GT(e.samples[0].output.norm(), 0.0);
  // After it, the expert's later labels differ from its own insertion's commands (other states).
  EXPECT_GT((r.samples.back().output - e.samples.back().output).norm(), 0.0);
}

// A run of tilted_config() driven by `driver`, each `every`-th step's sample labelled by `expert`.
TrialResult labelled_run(const std::string& driver, const std::string& expert, int every) {
  TrialConfig c = tilted_config();
  c.controller.kind = driver;
  c.dataset.label_with = expert;
  c.dataset.every = every;
  return run_trial(c);
}

TEST(ExpertRelabelling, ObjConstraintLabelsToo) {
  const TrialResult r = labelled_run("open-loop", "obj-constraint", 4);
  ASSERT_EQ(static_cast<int>(r.samples.size()), (r.n_steps + 3) / 4);
  for (const LearningSample& x : r.samples) {
    EXPECT_TRUE(x.relabelled);
    EXPECT_GT((x.output - x.executed).norm(), 0.0) << x.step;
  }
}

TEST(ExpertRelabelling, SelfOrTheDriversOwnKindIsPlainCloning) {
  const TrialResult r = labelled_run("obj-constraint", "obj-constraint", 5);
  ASSERT_FALSE(r.samples.empty());
  for (const LearningSample& x : r.samples) {
    EXPECT_FALSE(x.relabelled);
    EXPECT_EQ((x.output - r.steps[static_cast<size_t>(x.step)].delta_x).norm(), 0.0);
  }
}

TEST(ExpertRelabelling, LabelsNeedRecordedSamples) {
  TrialConfig c = tilted_config();
  c.dataset.record = false;
  c.dataset.label_with = "iso-constraint";
  try {
    const InsertionModel model(c);
    FAIL() << "accepted label_with without dataset.record";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dataset.label_with"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace needlesteer::control
