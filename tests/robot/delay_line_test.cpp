// Delay line and speed-limited stepping.
#include "robot/delay_line.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include "robot/pose_speed_limiter.hpp"

namespace needlesteer::robot {
namespace {

Pose at(double x) { return Pose{Vec3(x, 0, 0), Mat3::Identity()}; }

TEST(DelayLine, DeliversEachPoseExactlyLatencyLater) {
  DelayLine d(0.03);
  d.reset(at(-1));
  for (int k = 0; k < 1000; ++k) d.push(at(k), k * 0.01);  // issued every 10 ms
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    // At t the pose issued at t - 30 ms is the newest delivered.
    EXPECT_EQ(d.output_at(t).p.x(), k >= 3 ? k - 3 : -1) << t;
  }
  EXPECT_EQ(d.in_flight(), 3u);
}

TEST(DelayLine, ZeroLatencyIsImmediate) {
  DelayLine d(0.0);
  d.reset(at(0));
  d.push(at(5), 1.0);
  EXPECT_EQ(d.output_at(0.5).p.x(), 0);
  EXPECT_EQ(d.output_at(1.0).p.x(), 5);
}

TEST(PoseSpeedLimiter, ClipsTranslationAndRotationIndependently) {
  const Pose from = at(0);
  const Pose to{Vec3(0.3, 0.4, 0), so3_exp(Vec3(0, 0, 1.0))};
  const Pose s = step_towards(from, to, 0.05, 0.1);
  EXPECT_NEAR((s.p - from.p).norm(), 0.05, 1e-15);
  EXPECT_NEAR((s.p - from.p).normalized().dot(Vec3(0.6, 0.8, 0)), 1.0, 1e-15);
  EXPECT_LT((so3_log(s.R) - Vec3(0, 0, 0.1)).norm(), 1e-14);
  const Pose near = step_towards(from, to, 1.0, 0.1);
  EXPECT_EQ(near.p, to.p);  // within its limit: lands exactly
}

}  // namespace
}  // namespace needlesteer::robot
