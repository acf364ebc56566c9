#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <vector>

#include "control/objectives.hpp"

namespace needlesteer::control {
namespace {

// A straight needle along x: base at -0.15, tip at +0.02, 13 nodes; entry point at the origin.
std::vector<Vec3> straight_needle(const Mat3& R = Mat3::Identity(), const Vec3& shift = Vec3::Zero()) {
  std::vector<Vec3> n;
  for (int i = 0; i < 13; ++i) n.push_back(R * Vec3(-0.15 + 0.17 * i / 12.0, 0, 0) + shift);
  return n;
}

ObjectiveInputs aligned(const std::vector<Vec3>& needle) {
  ObjectiveInputs in;
  in.needle = needle;
  in.target = needle.back();
  in.target_tangent = Vec3(3, 0, 0);
  in.tip_direction = Vec3::UnitX();
  in.base_direction = Vec3::UnitX();
  in.entry_point = Vec3::Zero();
  return in;
}

TEST(Objectives, ZeroWhenTipTrajectoryAndEntryAreAligned) {
  const auto needle = straight_needle();
  const Objectives o = compute_objectives(aligned(needle));
  EXPECT_EQ(o.vector().size(), 8);
  EXPECT_LT(o.vector().norm(), 1e-15);
}

TEST(Objectives, KnownValuesForConstructedMisalignments) {
  const auto needle = straight_needle();
  ObjectiveInputs in = aligned(needle);
  in.target = needle.back() + Vec3(0.001, -0.002, 0.003);
  in.tip_direction = so3_exp(Vec3(0, 0, 0.3)) * Vec3::UnitX();   // theta_1 = 0.3
  in.base_direction = so3_exp(Vec3(0, 0.2, 0)) * Vec3::UnitX();  // theta_2 = 0.2
  in.entry_point = Vec3(0.0, 0.001, -0.0005);                    // off the shaft
  const Objectives o = compute_objectives(in);
  EXPECT_NEAR((o.e_p - Vec3(0.001, -0.002, 0.003)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(o.theta1, 0.3, 1e-14);
  // e = (entry - base) / |.| is tilted from x by atan(|entry_yz| / 0.15), n by 0.2 about y.
  const Vec3 e = (in.entry_point - needle.front()).normalized();
  EXPECT_NEAR(o.theta2, std::acos(e.dot(in.base_direction)), 1e-12);
  EXPECT_GT(o.theta2, 0.19);
  EXPECT_NEAR((o.e_rcm - Vec3(0.0, 0.001, -0.0005)).norm(), 0.0, 1e-15);
}

TEST(Objectives, RcmErrorIsPerpendicularToABentShaft) {
  // Needle bent at the origin: the entry point's projection is on the nearest segment.
  std::vector<Vec3> needle = {{-0.1, 0, 0}, {0, 0, 0}, {0.1, 0.1, 0}};
  ObjectiveInputs in = aligned(needle);
  in.entry_point = Vec3(0.05, 0.06, 0.0);
  const Objectives o = compute_objectives(in);
  const Vec3 seg = Vec3(1, 1, 0).normalized();
  EXPECT_NEAR(o.e_rcm.dot(seg), 0.0, 1e-15);
  EXPECT_NEAR(o.e_rcm.norm(), 0.01 / std::sqrt(2.0), 1e-15);
}

TEST(Objectives, RobustAngleNeverReturnsNaN) {
  const Vec3 a(1, 1e-17, 0);
  EXPECT_EQ(robust_angle(a, a * (1 + 1e-16)), 0.0);
  EXPECT_NEAR(robust_angle(Vec3::UnitX(), -Vec3::UnitX()), M_PI, 1e-15);
  EXPECT_NEAR(robust_angle(Vec3::UnitX(), Vec3::UnitY() * 5), M_PI / 2, 1e-15);
  EXPECT_EQ(robust_angle(Vec3::Zero(), Vec3::UnitY()), 0.0);
  EXPECT_NEAR(robust_angle(Vec3(1, 1e-9, 0), Vec3::UnitX()), 1e-9, 1e-20);  // acos would give 0 or worse
}

TEST(Objectives, WeightsScaleEachObjective) {
  Objectives o;
  o.e_p = {1, 2, 3};
  o.theta1 = 0.5;
  o.theta2 = 0.25;
  o.e_rcm = {4, 5, 6};
  ObjectiveWeights w;
  w.position = 2;
  w.theta1 = 0.1;
  w.theta2 = 3;
  w.rcm = 0.5;
  w.rcm_radius = 0.0;  // the constant RCM weight
  Vec8 expected;
  expected << 2, 4, 6, 0.05, 0.75, 2, 2.5, 3;
  EXPECT_NEAR((weighted_objectives(o, w) - expected).norm(), 0.0, 1e-15);
}

TEST(Objectives, RcmWeightDoublesAtItsRadiusAndGrowsPastIt) {
  ObjectiveWeights w;
  w.rcm = 0.1;
  w.rcm_radius = 1e-3;
  const Vec3 dir = Vec3(1, -2, 2) / 3.0;
  EXPECT_NEAR(weighted_rcm(1e-6 * dir, w).norm() / 1e-6, 0.1, 1e-6 * 0.1);           // small push: rcm (1 + 1e-6)
  EXPECT_NEAR((weighted_rcm(1e-3 * dir, w) - 0.2 * 1e-3 * dir).norm(), 0.0, 1e-16);  // at the radius: 2 rcm
  EXPECT_NEAR((weighted_rcm(3e-3 * dir, w) - 1.0 * 3e-3 * dir).norm(), 0.0, 1e-15);  // 3 radii: 10 rcm
  w.rcm_radius = 0.0;
  EXPECT_EQ(weighted_rcm(3e-3 * dir, w), 0.1 * 3e-3 * dir);
  EXPECT_EQ(weighted_rcm_derivative(3e-3 * dir, w), 0.1 * Mat3::Identity());
}

TEST(Objectives, RcmDerivativeMatchesFiniteDifferences) {
  ObjectiveWeights w;
  w.rcm_radius = 0.8e-3;
  const Vec3 e(1.1e-3, -0.4e-3, 0.7e-3);
  const Mat3 D = weighted_rcm_derivative(e, w);
  Mat3 fd;
  const double h = 1e-9;
  for (int i = 0; i < 3; ++i) {
    Vec3 d = Vec3::Zero();
    d[i] = h;
    fd.col(i) = (weighted_rcm(e + d, w) - weighted_rcm(e - d, w)) / (2 * h);
  }
  ASSERT_GT((D - w.rcm * Mat3::Identity()).norm(), 0.5 * w.rcm);  // guard: the growth term matters here
  EXPECT_LT((D - fd).norm(), 1e-6 * D.norm()) << D << "\n" << fd;
}

}  // namespace
}  // namespace needlesteer::control
