// The learning-rate schedules, epoch by epoch.
#include "learn/lr_schedule.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace needlesteer::learn {
namespace {

ScheduleConfig kind(const char* k) {
  ScheduleConfig c;
  c.kind = k;
  return c;
}

TEST(LrSchedule, NoneKeepsTheRate) {
  LrSchedule s(kind("none"), 0.01, 10);
  for (int e = 1; e <= 10; ++e) EXPECT_EQ(s.after_epoch(e, 1.0), 0.01);
}

TEST(LrSchedule, StepMultipliesEveryStepEpochs) {
  ScheduleConfig c = kind("step");
  c.step_epochs = 3;
  c.factor = 0.1;
  LrSchedule s(c, 1.0, 10);
  std::vector<double> rates{s.rate()};  // epoch 1
  for (int e = 1; e < 8; ++e) rates.push_back(s.after_epoch(e, 1.0));
  const std::vector<double> want{1, 1, 1, 0.1, 0.1, 0.1, 0.01, 0.01};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(rates[i], want[i], 1e-15) << "epoch " << i + 1;
}

TEST(LrSchedule, PlateauReducesAfterPatienceEpochsWithoutImprovementDownToTheFloor) {
  ScheduleConfig c = kind("plateau");
  c.plateau_patience = 2;
  c.factor = 0.5;
  c.min_learning_rate = 0.3;
  LrSchedule s(c, 1.0, 20);
  EXPECT_EQ(s.after_epoch(1, 1.0), 1.0);   // first: the best
  EXPECT_EQ(s.after_epoch(2, 0.9), 1.0);   // better
  EXPECT_EQ(s.after_epoch(3, 0.9), 1.0);   // 1 bad (equal is not better)
  EXPECT_EQ(s.after_epoch(4, 0.95), 0.5);  // 2 bad: reduce
  EXPECT_EQ(s.after_epoch(5, 0.95), 0.5);
  EXPECT_EQ(s.after_epoch(6, 0.95), 0.3);  // floor
  EXPECT_EQ(s.after_epoch(7, 0.1), 0.3);
}

TEST(LrSchedule, CosineGoesFromTheRateToTheMinimumOverTheEpochs) {
  ScheduleConfig c = kind("cosine");
  c.min_learning_rate = 0.1;
  LrSchedule s(c, 1.1, 4);
  EXPECT_EQ(s.rate(), 1.1);
  EXPECT_NEAR(s.after_epoch(1, 1.0), 0.1 + 0.5 * (1 + std::cos(std::numbers::pi / 4)), 1e-12);
  EXPECT_NEAR(s.after_epoch(2, 1.0), 0.6, 1e-12);
  EXPECT_NEAR(s.after_epoch(4, 1.0), 0.1, 1e-12);
}

}  // namespace
}  // namespace needlesteer::learn
