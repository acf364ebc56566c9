// The ideal robot: reaches reachable commands each period, never faster than its limits.
#include "robot/ideal_robot.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/trial.hpp"

namespace needlesteer::robot {
namespace {

constexpr double kDt = 0.02;
const Pose kInitial{Vec3(0.01, 0.02, -0.03), so3_exp(Vec3(0.2, -0.1, 0.4))};

TEST(IdealRobot, ReachesACommandWithinTheSpeedLimitsInOnePeriod) {
  auto r = make_robot(RobotConfig{});  // ideal, 5 mm/s, 0.2 rad/s
  r->reset(kInitial, 1);
  // 2 mm/s insertion and 0.1 rad/s rotation: within the limits.
  const Pose target = kInitial.moved_by((Vec6() << 0, 0, 2e-3 * kDt, 0.1 * kDt, 0, 0).finished());
  r->command(target, 0.0);
  r->advance(kDt);
  EXPECT_EQ(r->actual_pose().p, target.p);
  EXPECT_EQ(r->actual_pose().R, target.R);
  EXPECT_DOUBLE_EQ(r->time(), kDt);
  EXPECT_TRUE(r->joints().array().isNaN().all());
}

TEST(IdealRobot, MovesAtMostTheSpeedLimitsAndThenArrives) {
  RobotConfig c;
  auto r = make_robot(c);
  r->reset(kInitial, 1);
  const Pose target = kInitial.moved_by((Vec6() << 3e-3, -4e-3, 0, 0, 0.1, 0).finished());  // 5 mm, 0.1 rad
  Pose prev = r->actual_pose();
  int k = 0;
  for (; k < 100 && (r->actual_pose().p != target.p || r->actual_pose().R != target.R); ++k) {
    r->command(target, k * kDt);
    r->advance(kDt);
    const Vec6 step = Pose::delta(prev, r->actual_pose());
    EXPECT_LE(step.head<3>().norm(), c.max_linear_speed * kDt * (1 + 1e-12));
    EXPECT_LE(step.tail<3>().norm(), c.max_angular_speed * kDt * (1 + 1e-9));
    prev = r->actual_pose();
  }
  // 5 mm at 5 mm/s takes 1 s = 50 periods; the 0.1 rad takes 25.
  EXPECT_EQ(k, 50);
  EXPECT_LT((r->actual_pose().p - target.p).norm(), 1e-15);
}

TEST(IdealRobot, CloneContinuesIdentically) {
  auto r = make_robot(RobotConfig{});
  r->reset(kInitial, 1);
  const Pose target = kInitial.moved_by((Vec6() << 1e-2, 0, 0, 0, 0, 0.3).finished());
  r->command(target, 0.0);
  r->advance(kDt);
  auto c = r->clone();
  for (Robot* x : {r.get(), c.get()}) x->advance(kDt);
  EXPECT_EQ(r->actual_pose().p, c->actual_pose().p);
  EXPECT_NE(r->actual_pose().p, kInitial.p);
}

TEST(IdealRobot, RejectsNonFiniteCommandsAndBadLimits) {
  auto r = make_robot(RobotConfig{});
  r->reset(kInitial, 1);
  Pose bad = kInitial;
  bad.R(0, 0) = kNaN;
  EXPECT_THROW(r->command(bad, 0.0), NumericalError);
  RobotConfig c;
  c.max_linear_speed = -1.0;
  EXPECT_THROW(make_robot(c), InputError);
}

}  // namespace
}  // namespace needlesteer::robot
