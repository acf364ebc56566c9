// UR3e with the Cartesian motion controller: convergence, latency, speed limits, registration,
// error outcomes, determinism. Tracking numbers are printed (and recorded as test properties).
#include "robot/ur3e_robot.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "core/trial.hpp"
#include "robot/tracking.hpp"

namespace needlesteer::robot {
namespace {

constexpr double kDt = 0.02;  // 50 Hz control period

const Pose kInitial{Vec3(0.05, -0.02, 0.12), so3_exp(Vec3(0.0, 1.2, 0.3))};

RobotConfig ur3e_config() {
  RobotConfig c;
  c.kind = "ur3e";
  c.ur3e.repeatability = 0.0;  // deterministic geometry unless a test wants noise
  return c;
}

// Quick and direct: no latency, a 20x error gain and a 10 rad/s rotation limit, so what a test
// sees is the controller's convergence, not the default limits.
RobotConfig stiff_config() {
  RobotConfig c = ur3e_config();
  c.ur3e.latency = 0.0;
  c.ur3e.error_scale = 20.0;
  c.max_angular_speed = 10.0;
  return c;
}

// Commands `target` for `periods` control periods, from the robot's time 0 on.
void hold_command(Robot& r, const Pose& target, int periods) {
  for (int k = 0; k < periods; ++k) {
    r.command(target, k * kDt);
    r.advance(kDt);
  }
}

double rotation_error(const Pose& a, const Pose& b) { return so3_log(a.R * b.R.transpose()).norm(); }

TEST(Ur3eRobot, AutoMountingStartsAtTheInitialPoseAndHomeJoints) {
  Ur3eRobot r(ur3e_config());
  r.reset(kInitial, 1);
  EXPECT_LT((r.actual_pose().p - kInitial.p).norm(), 1e-12);
  EXPECT_LT(rotation_error(r.actual_pose(), kInitial), 1e-12);
  EXPECT_LT((r.joints() - ur3e::home_joints()).norm(), 1e-15);
  // Holding the initial command keeps it there.
  hold_command(r, kInitial, 50);
  EXPECT_LT((r.actual_pose().p - kInitial.p).norm(), 1e-12);
}

TEST(Ur3eRobot, HighGainsWithoutLatencyConvergeToTheCommand) {
  RobotConfig c = stiff_config();
  c.max_linear_speed = 1.0;
  Ur3eRobot r(c);
  r.reset(kInitial, 1);
  const Pose target = kInitial.moved_by((Vec6() << 5e-3, -3e-3, 4e-3, 0.05, -0.03, 0.02).finished());
  ASSERT_GT((target.p - kInitial.p).norm(), 5e-3);
  hold_command(r, target, 50);
  EXPECT_LT((r.actual_pose().p - target.p).norm(), 1e-7);
  EXPECT_LT(rotation_error(r.actual_pose(), target), 1e-6);
}

TEST(Ur3eRobot, StepResponseWithDefaultsSettlesAndReportsItsRiseTime) {
  Ur3eRobot r(ur3e_config());
  r.reset(kInitial, 1);
  Pose target = kInitial;
  target.p.x() += 1e-3;
  double t90 = -1;
  for (int k = 0; k < 75; ++k) {
    r.command(target, k * kDt);
    r.advance(kDt);
    if (t90 < 0 && (r.actual_pose().p - target.p).norm() < 1e-4) t90 = r.time();
  }
  std::printf(
      "UR3e defaults, 1 mm step: 90%% rise time %.0f ms (latency %.0f ms, speed limit 5 mm/s), final error %.2e m\n",
      t90 * 1e3, ur3e_config().ur3e.latency * 1e3, (r.actual_pose().p - target.p).norm());
  ::testing::Test::RecordProperty("step_rise_time_90_ms", std::to_string(t90 * 1e3));
  // At least the latency plus the 0.18 s the 5 mm/s limit needs for 0.9 mm; settled within 1.5 s.
  EXPECT_GT(t90, 0.02 + 0.18);
  EXPECT_LT(t90, 0.6);
  EXPECT_LT((r.actual_pose().p - target.p).norm(), 1e-6);
}

TEST(Ur3eRobot, LatencyDelaysTheResponseByExactlyTheLatency) {
  RobotConfig c = ur3e_config();
  const Pose target = kInitial.moved_by((Vec6() << 2e-3, 1e-3, -1e-3, 0.02, 0.0, 0.0).finished());
  auto response = [&](double latency) {
    c.ur3e.latency = latency;
    Ur3eRobot r(c);
    r.reset(kInitial, 1);
    std::vector<Vec3> p;
    for (int k = 0; k < 40; ++k) {
      r.command(target, k * kDt);
      r.advance(kDt);
      p.push_back(r.actual_pose().p);
    }
    return p;
  };
  const auto p0 = response(0.0), p40 = response(0.04);  // 40 ms = 2 control periods
  ASSERT_GT((p0.back() - kInitial.p).norm(), 1e-3);     // it moved
  EXPECT_LT((p40[0] - kInitial.p).norm(), 1e-15);       // nothing delivered yet
  EXPECT_LT((p40[1] - kInitial.p).norm(), 1e-15);
  EXPECT_GT((p40[2] - kInitial.p).norm(), 1e-6);
  for (std::size_t k = 0; k + 2 < p0.size(); ++k) EXPECT_LT((p40[k + 2] - p0[k]).norm(), 1e-12) << k;
}

// 10 mm amplitude, 4 s period sine along x. With the default 5 mm/s Cartesian limit the arm
// cannot follow a 15.7 mm/s peak speed, so the controller's own lag is measured with the limit
// raised; both are printed.
TEST(Ur3eRobot, SineTrackingLagIsTheLatencyPlusTheControllerLag) {
  const auto sine = [](double t) {
    Pose p = kInitial;
    p.p.x() += 10e-3 * std::sin(2 * M_PI * std::max(t, 0.0) / 4.0);
    return p;
  };
  for (const double latency : {0.0, 0.05}) {
    RobotConfig c = ur3e_config();
    c.ur3e.latency = latency;
    c.max_linear_speed = 0.05;
    Ur3eRobot r(c);
    const TrackingStats s = track_reference(r, sine, 8.0, kDt, 4.0);
    std::printf(
        "UR3e sine 10 mm / 4 s, latency %.0f ms: lag %.0f ms, rms error %.3f mm, max %.3f mm, rms after lag %.4f mm\n",
        latency * 1e3, s.lag * 1e3, s.rms_error * 1e3, s.max_error * 1e3, s.rms_after_lag * 1e3);
    ::testing::Test::RecordProperty("sine_lag_ms_latency_" + std::to_string(static_cast<int>(latency * 1e3)),
                                    std::to_string(s.lag * 1e3));
    EXPECT_GT(s.lag, latency + 0.02);  // the controller adds a lag of its own
    EXPECT_LT(s.lag, latency + 0.3);
    EXPECT_GT(s.rms_error, 1e-4);                   // non-trivial
    EXPECT_LT(s.rms_after_lag, 0.1 * s.rms_error);  // what remains is mostly a pure delay
  }
  RobotConfig slow = ur3e_config();
  Ur3eRobot r(slow);
  const TrackingStats s = track_reference(r, sine, 8.0, kDt, 4.0);
  std::printf("UR3e sine 10 mm / 4 s, default 5 mm/s limit: lag %.0f ms, rms error %.3f mm, max %.3f mm\n", s.lag * 1e3,
              s.rms_error * 1e3, s.max_error * 1e3);
  EXPECT_GT(s.max_error, 3e-3);  // the speed limit dominates
}

TEST(Ur3eRobot, JointSpeedLimitsAreNeverExceeded) {
  RobotConfig c = stiff_config();
  c.ur3e.error_scale = 50.0;
  c.ur3e.joint_speed_scale = 0.1;
  c.max_linear_speed = 1.0;
  Ur3eRobot r(c);
  r.reset(kInitial, 1);
  const Pose target = kInitial.moved_by((Vec6() << 0.05, 0.03, -0.04, 0.4, 0.2, -0.3).finished());
  for (int k = 0; k < 250; ++k) {
    r.command(target, k * kDt);
    r.advance(kDt);
    for (int i = 0; i < 6; ++i)
      ASSERT_LE(std::abs(r.joint_speeds()[i]), 0.1 * ur3e::kMaxJointSpeed[i] * (1 + 1e-12)) << "joint " << i;
  }
  EXPECT_GT(r.peak_joint_speed_ratio(), 0.1 * 0.999);  // the limit was binding
  EXPECT_LE(r.peak_joint_speed_ratio(), 0.1 * (1 + 1e-12));
  EXPECT_LT((r.actual_pose().p - target.p).norm(), 1e-4);  // and it still gets there
}

TEST(Ur3eRobot, FixedMountingConvertsBetweenSimulationAndRobotFrames) {
  RobotConfig c = ur3e_config();
  c.ur3e.mounting = "fixed";
  c.ur3e.base_position = Vec3(0.3, -0.2, 0.1);
  c.ur3e.base_rotation = Vec3(0.0, 0.0, M_PI / 2);  // base x axis along sim y
  c.ur3e.latency = 0.0;
  c.max_linear_speed = 1.0;
  const Pose base{c.ur3e.base_position, so3_exp(c.ur3e.base_rotation)};
  Vec6 q = ur3e::home_joints();
  q[0] = 0.3;
  const Pose initial = base * ur3e_flange_pose(q);
  Ur3eRobot r(c);
  r.reset(initial, 1);
  EXPECT_LT((r.joints() - q).norm(), 1e-9);  // the home-side branch
  EXPECT_LT((r.actual_pose().p - initial.p).norm(), 1e-12);
  // A sim-frame displacement along +x moves the EEF along sim +x (base -y).
  Pose target = initial;
  target.p.x() += 2e-3;
  hold_command(r, target, 50);
  const Vec3 moved = r.actual_pose().p - initial.p;
  EXPECT_NEAR(moved.x(), 2e-3, 1e-6);
  EXPECT_LT(std::hypot(moved.y(), moved.z()), 1e-6);
}

TEST(Ur3eRobot, UnreachableFixedMountingIsAnInputError) {
  RobotConfig c = ur3e_config();
  c.ur3e.mounting = "fixed";
  Ur3eRobot r(c);
  EXPECT_THROW(r.reset(Pose{Vec3(2.0, 0.0, 0.0), Mat3::Identity()}, 1), InputError);
}

TEST(Ur3eRobot, CommandOutsideTheWorkspaceIsANumericalError) {
  Ur3eRobot r(ur3e_config());
  r.reset(kInitial, 1);
  Pose far = kInitial;
  far.p.x() += 1.5;
  EXPECT_THROW(r.command(far, 0.0), NumericalError);
  Pose nan = kInitial;
  nan.p.y() = kNaN;
  EXPECT_THROW(r.command(nan, 0.0), NumericalError);
}

// Winding wrist 3 (a flange spin commanded step by step, as a cable would wind) reaches
// its -360 deg limit after about one turn.
TEST(Ur3eRobot, DrivingIntoAJointPositionLimitIsANumericalError) {
  Ur3eRobot r(stiff_config());
  r.reset(kInitial, 1);
  Pose target = kInitial;
  double min_q6 = 0.0;
  int k = 0;
  try {
    for (; k < 300; ++k) {
      target.R = target.R * so3_exp(Vec3(0, 0, -0.05));  // -2.5 rad/s about the flange axis
      r.command(target, k * kDt);
      r.advance(kDt);
      min_q6 = std::min(min_q6, r.joints()[5]);
    }
    ADD_FAILURE() << "no joint limit reached";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 6"), std::string::npos) << e.what();
  }
  EXPECT_LT(min_q6, -5.5);  // it wound almost a full turn first
  EXPECT_GT(k, 100);
}

TEST(Ur3eRobot, ReachingAWristSingularityIsANumericalError) {
  RobotConfig c = stiff_config();
  c.ur3e.mounting = "fixed";
  Vec6 q = ur3e::home_joints();
  q[4] = -0.1;  // wrist 2 near zero: joints 4 and 6 nearly aligned
  Ur3eRobot r(c);
  r.reset(ur3e_flange_pose(q), 1);
  ASSERT_GT(r.min_singular_value(), 1e-3);
  Vec6 qs = q;
  qs[4] = -1e-4;
  const Pose target = ur3e_flange_pose(qs);
  EXPECT_THROW(hold_command(r, target, 200), NumericalError);
}

TEST(Ur3eRobot, NoiseIsBoundedSeededAndClonedWithTheState) {
  RobotConfig c = ur3e_config();
  c.ur3e.repeatability = 3e-5;
  Ur3eRobot a(c), b(c), other(c);
  a.reset(kInitial, 42);
  b.reset(kInitial, 42);
  other.reset(kInitial, 43);
  double max_offset = 0.0;
  bool differs = false;
  std::unique_ptr<Robot> copy;
  for (int k = 0; k < 100; ++k) {
    for (Robot* r : {static_cast<Robot*>(&a), static_cast<Robot*>(&b), static_cast<Robot*>(&other)}) {
      r->command(kInitial, k * kDt);
      r->advance(kDt);
    }
    if (k == 50) copy = a.clone();
    if (copy && k > 50) {
      copy->command(kInitial, k * kDt);
      copy->advance(kDt);
      EXPECT_EQ(copy->actual_pose().p, a.actual_pose().p);
    }
    EXPECT_EQ(a.actual_pose().p, b.actual_pose().p);
    differs = differs || a.actual_pose().p != other.actual_pose().p;
    const Vec3 off = a.actual_pose().p - kInitial.p;
    max_offset = std::max(max_offset, off.cwiseAbs().maxCoeff());
  }
  EXPECT_TRUE(differs);
  EXPECT_GT(max_offset, 1e-5);
  EXPECT_LE(max_offset, 3e-5 + 1e-12);
}

TEST(Ur3eRobot, BadConfigurationIsAnInputError) {
  RobotConfig c = ur3e_config();
  c.ur3e.controller_rate = 0.0;
  EXPECT_THROW(Ur3eRobot{c}, InputError);
  c = ur3e_config();
  c.ur3e.damping = kNaN;
  EXPECT_THROW(Ur3eRobot{c}, InputError);
  c = ur3e_config();
  c.kind = "kuka";
  EXPECT_THROW(make_robot(c), InputError);
}

}  // namespace
}  // namespace needlesteer::robot
