// summarize() (core/trial.cpp) against values worked out by hand: the end values, the means and
// maximum over every recorded step, and the phase timings' medians over the last 10% of the
// steps (at least one; an even count averages the two middle values).
#include <gtest/gtest.h>

#include <cmath>

#include "core/trial.hpp"

namespace needlesteer {
namespace {

// Step i of n: tip_error i mm, theta1 0.01 (even i) / 0.03 (odd i), theta2 0.5 except 1.5 at
// the last step, rcm_error 0 for i < n / 2 and 2 mm after, depth i mm; timings 100, 2 and 50 ms
// before the tail, the given values in it.
TrialResult made_up(int n, const std::vector<double>& mm, const std::vector<double>& inv,
                    const std::vector<double>& fe) {
  TrialResult r;
  const int tail = static_cast<int>(mm.size());
  for (int i = 0; i < n; ++i) {
    StepSample s;
    s.step = i;
    s.tip_error = 1e-3 * i;
    s.theta1 = i % 2 == 0 ? 0.01 : 0.03;
    s.theta2 = i == n - 1 ? 1.5 : 0.5;
    s.rcm_error = i < n / 2 ? 0.0 : 2e-3;
    s.depth = 1e-3 * i;
    const int k = i - (n - tail);
    s.mm_ms = k >= 0 ? mm[k] : 100.0;
    s.inv_ms = k >= 0 ? inv[k] : 2.0;
    s.fe_ms = k >= 0 ? fe[k] : 50.0;
    r.steps.push_back(s);
  }
  return r;
}

TEST(Summarize, FortyStepsByHand) {
  // 40 steps: the tail is the last 4; medians of {3, 10, 1, 6} = 4.5 (the mean would be 5),
  // {8, 8, 0, 4} = 6, {1, 2, 3, 4} = 2.5.
  const TrialSummary s = summarize(made_up(40, {3, 10, 1, 6}, {8, 8, 0, 4}, {1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(s.end_tip_error, 39e-3);
  EXPECT_DOUBLE_EQ(s.end_theta1, 0.03);
  EXPECT_DOUBLE_EQ(s.end_theta2, 1.5);
  EXPECT_DOUBLE_EQ(s.end_rcm_error, 2e-3);
  EXPECT_DOUBLE_EQ(s.end_depth, 39e-3);
  EXPECT_DOUBLE_EQ(s.mean_tip_error, 19.5e-3);  // (0 + ... + 39) / 40 mm
  EXPECT_DOUBLE_EQ(s.max_tip_error, 39e-3);
  EXPECT_DOUBLE_EQ(s.mean_theta1, 0.02);     // 20 x 0.01 + 20 x 0.03 over 40
  EXPECT_DOUBLE_EQ(s.mean_theta2, 0.525);    // (39 x 0.5 + 1.5) / 40
  EXPECT_DOUBLE_EQ(s.mean_rcm_error, 1e-3);  // 20 x 2 mm over 40
  EXPECT_DOUBLE_EQ(s.mean_step_ms, 138.05);  // (36 x 152 + 20 + 20 + 10) / 40
  EXPECT_DOUBLE_EQ(s.end_mm_ms, 4.5);
  EXPECT_DOUBLE_EQ(s.end_inv_ms, 6.0);
  EXPECT_DOUBLE_EQ(s.end_fe_ms, 2.5);
}

TEST(Summarize, OddTailAndTheOneStepFloor) {
  // 35 steps: a tail of 3 (35 / 10, rounded down); the middle value of each.
  const TrialSummary a = summarize(made_up(35, {7, 1, 5}, {0.5, 0.25, 0.75}, {9, 9, 1}));
  EXPECT_DOUBLE_EQ(a.end_mm_ms, 5.0);
  EXPECT_DOUBLE_EQ(a.end_inv_ms, 0.5);
  EXPECT_DOUBLE_EQ(a.end_fe_ms, 9.0);
  EXPECT_DOUBLE_EQ(a.mean_tip_error, 17e-3);           // (0 + ... + 34) / 35 mm
  EXPECT_DOUBLE_EQ(a.mean_rcm_error, 2e-3 * 18 / 35);  // steps 17..34 at 2 mm
  // 5 steps: 5 / 10 = 0, at least one: the last step's timings.
  const TrialSummary b = summarize(made_up(5, {3}, {4}, {6}));
  EXPECT_DOUBLE_EQ(b.end_mm_ms, 3.0);
  EXPECT_DOUBLE_EQ(b.end_inv_ms, 4.0);
  EXPECT_DOUBLE_EQ(b.end_fe_ms, 6.0);
  EXPECT_DOUBLE_EQ(b.mean_step_ms, (4 * 152.0 + 13.0) / 5);
  // No steps: every metric NaN.
  const TrialSummary none = summarize(TrialResult{});
  EXPECT_TRUE(std::isnan(none.end_tip_error));
  EXPECT_TRUE(std::isnan(none.mean_tip_error));
  EXPECT_TRUE(std::isnan(none.end_mm_ms));
  EXPECT_TRUE(std::isnan(none.mean_step_ms));
}

}  // namespace
}  // namespace needlesteer
