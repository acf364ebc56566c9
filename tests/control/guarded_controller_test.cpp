// controller.guard: the hand-over rule on scripted scores, and a guarded fcn insertion that hands
// its steps to obj-constraint once its input leaves what the (scripted) guard calls known.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <filesystem>

#include "control/guarded_controller.hpp"
#include "control/insertion_trial.hpp"
#include "control_test_util.hpp"
#include "core/error.hpp"
#include "nn/nn_test_models.hpp"

namespace needlesteer::control {
namespace {

using nn::testing::random_model;

TEST(GuardHysteresis, HandsOverAboveOneHoldsAndHandsBackBelowTheRelease) {
  GuardHysteresis h(0.8, 3);
  const double scores[] = {0.5, 1.0, 1.2, 0.5, 0.5, 0.9, 0.7, 0.9, 1.01, 0.1, 0.1, 0.1};
  const bool fallback[] = {false, false, true, true, true, true, false, false, true, true, true, false};
  for (std::size_t i = 0; i < std::size(scores); ++i) EXPECT_EQ(h.update(scores[i]), fallback[i]) << "step " << i;
  GuardHysteresis nan(0.8, 1);
  EXPECT_FALSE(nan.update(std::nan("")));  // a NaN input is the network's (and fails its trial)
}

class GuardedInsertion : public nn::testing::ScratchDir {
 protected:
  // A network that pushes along x (0.04 mm a period: the open-loop push), as in the learned
  // controller's insertion test.
  nn::ModelFile pushing_model() {
    nn::ModelFile m = random_model(nn::testing::fcn({16, 16}), 9);
    m.output_scaler.mean << 4e-5, 0, 0, 0, 0, 0;
    m.output_scaler.scale.setConstant(1e-6);
    return m;
  }
};

TEST_F(GuardedInsertion, TheFallbackCommandsOnceTheInputLeavesTheGuardsRange) {
  TrialConfig c = needlesteer::testing::coarse_gel_trial(0.006, 0.0, "fcn");
  nn::ModelFile m = pushing_model();
  nn::write_model_file(dir_ / "plain.nsmodel", m);
  c.controller.model = "plain.nsmodel";
  // An old model (no guard) runs unguarded, and refuses controller.guard.enabled.
  const TrialResult plain = needlesteer::testing::run_trial_program(c, 0, 1, dir_.string());
  ASSERT_EQ(plain.status, TrialStatus::kDone) << plain.reason;
  EXPECT_EQ(plain.handed_over_steps, -1);
  for (const StepSample& s : plain.steps) EXPECT_EQ(s.handed_over, -1);
  c.controller.guard.enabled = true;
  try {
    InsertionModel bad(c, dir_.string());
    ADD_FAILURE() << "a model without a guard was accepted for controller.guard";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.nsmodel: holds no guard"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--guard-for"), std::string::npos) << e.what();
  }

  // A guard that looks at the EEF's x alone (standardized: metres from the start): score 1
  // halfway through the insertion's advance.
  const double x0 = plain.steps.front().eef_pose[0], x1 = plain.steps.back().eef_pose[0];
  ASSERT_GT(x1 - x0, 0.004);
  m.input_scaler.mean[0] = x0;
  m.input_scaler.scale[0] = 1.0;
  nn::InputGuard g;
  g.means = Eigen::MatrixXd::Zero(1, 14);
  g.whitening = Eigen::MatrixXd::Zero(14, 14);
  g.whitening(0, 0) = 1.0;
  g.threshold = 0.5 * (x1 - x0);
  m.guard = g;
  nn::write_model_file(dir_ / "guarded.nsmodel", m);
  c.controller.model = "guarded.nsmodel";
  c.controller.guard.hold_steps = 5;
  const TrialResult r = needlesteer::testing::run_trial_program(c, 0, 1, dir_.string());
  ASSERT_EQ(r.status, TrialStatus::kDone) << r.reason;
  int handed = 0, first = -1;
  for (const StepSample& s : r.steps) {
    ASSERT_TRUE(s.handed_over == 0 || s.handed_over == 1) << s.step;
    ASSERT_TRUE(std::isfinite(s.guard_score));
    if (s.handed_over == 1 && first < 0) first = s.step;
    handed += s.handed_over;
    // The network commands while the score is at most 1; once over it, the fallback keeps the
    // steps (the EEF only moves on, the score never falls under the release).
    EXPECT_EQ(s.handed_over == 1, first >= 0) << s.step;
    if (first < 0) {
      EXPECT_LE(s.guard_score, 1.0) << s.step;
    }
  }
  ASSERT_GT(first, 0);
  EXPECT_GT(r.steps[static_cast<std::size_t>(first)].guard_score, 1.0);
  EXPECT_EQ(r.handed_over_steps, handed);  // every step is recorded (record.every 1)
  EXPECT_GT(handed, 20);
  EXPECT_LT(handed, static_cast<int>(r.steps.size()) - 20);
  EXPECT_GT(r.steps.back().depth, 0.005);  // obj-constraint took the insertion to its end

  // The same file with the guard off: the network alone, nothing recorded.
  c.controller.guard.enabled = false;
  const TrialResult off = needlesteer::testing::run_trial_program(c, 0, 1, dir_.string());
  EXPECT_EQ(off.handed_over_steps, -1);
}

}  // namespace
}  // namespace needlesteer::control
