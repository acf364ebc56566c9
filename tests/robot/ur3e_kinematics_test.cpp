// UR3e kinematics against hand-derived DH values, finite differences and IK round trips.
#include "robot/ur3e_kinematics.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include "core/rng.hpp"

namespace needlesteer::robot {
namespace {

using ur3e::kA;
using ur3e::kD;
constexpr double kPi = std::numbers::pi;

Vec6 joints(double q1, double q2, double q3, double q4, double q5, double q6) {
  Vec6 q;
  q << q1, q2, q3, q4, q5, q6;
  return q;
}

void expect_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << " expected " << b.transpose();
}

// All joints at zero: the arm lies stretched along -x. Walking the DH chain by hand:
// o1 = (0,0,d1), R01 = Rx(90): z1 = -y; o3 = (a2+a3, 0, d1); o4 = o3 + d4 z3 = o3 - d4 y;
// R04 = Rx(180): z4 = -z; o5 = o4 - d5 z; R05 = Rx(90): z5 = -y; o6 = o5 - d6 y.
TEST(Ur3eKinematics, ZeroConfigurationMatchesHandDerivedPose) {
  Ur3eFrames f;
  ur3e_frames(Vec6::Zero(), f);
  expect_near(f[6].p, Vec3(kA[1] + kA[2], -(kD[3] + kD[5]), kD[0] - kD[4]), 1e-14);
  expect_near(f[4].p, Vec3(kA[1] + kA[2], -kD[3], kD[0]), 1e-14);
  const Mat3 Rx90 = (Mat3() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished();
  EXPECT_LT((f[6].R - Rx90).norm(), 1e-14);
  EXPECT_GT(f[6].p.norm(), 0.4);  // non-trivial
}

// Joint 1 at +-90 deg turns the whole zero pose about the base z axis.
TEST(Ur3eKinematics, ShoulderPanRotatesZeroPoseAboutBaseZ) {
  const Vec3 p0(kA[1] + kA[2], -(kD[3] + kD[5]), kD[0] - kD[4]);
  expect_near(ur3e_flange_pose(joints(kPi / 2, 0, 0, 0, 0, 0)).p, Vec3(-p0.y(), p0.x(), p0.z()), 1e-14);
  expect_near(ur3e_flange_pose(joints(-kPi / 2, 0, 0, 0, 0, 0)).p, Vec3(p0.y(), -p0.x(), p0.z()), 1e-14);
}

// Joint 2 at -90 deg raises the arm: a rotation by +90 deg about +y through o1, so a vector
// (x, y, z) from o1 becomes (z, y, -x): flange = (-d5, -(d4+d6), d1 - (a2+a3)), 0.6086 m high.
// At +90 deg the arm points down: (x, y, z) -> (-z, y, x).
TEST(Ur3eKinematics, ShoulderLiftRaisesAndLowersTheArm) {
  expect_near(ur3e_flange_pose(joints(0, -kPi / 2, 0, 0, 0, 0)).p,
              Vec3(-kD[4], -(kD[3] + kD[5]), kD[0] - (kA[1] + kA[2])), 1e-14);
  expect_near(ur3e_flange_pose(joints(0, kPi / 2, 0, 0, 0, 0)).p,
              Vec3(kD[4], -(kD[3] + kD[5]), kD[0] + (kA[1] + kA[2])), 1e-14);
}

// Elbow at +90 deg: the forearm (and wrist, rigidly) turns about the elbow axis (-y through
// o2 = (a2, 0, d1)): a vector (x, y, z) from o2 becomes (-z, y, x) (rotation by -90 about +y).
TEST(Ur3eKinematics, ElbowFoldsTheForearm) {
  const Vec3 o2(kA[1], 0, kD[0]);
  const Vec3 v(kA[2], -(kD[3] + kD[5]), -kD[4]);  // o6 - o2 at zero
  expect_near(ur3e_flange_pose(joints(0, 0, kPi / 2, 0, 0, 0)).p, o2 + Vec3(-v.z(), v.y(), v.x()), 1e-14);
}

// Wrist 2 (joint 5) at +90 deg swings the d6 offset about z4 = -z through o5: the last link,
// pointing along -y at zero, then points along -x... (-y rotated by -90 deg about z) = (-1, 0, 0).
TEST(Ur3eKinematics, WristTwoSwingsTheLastLink) {
  const Vec3 o5(kA[1] + kA[2], -kD[3], kD[0] - kD[4]);
  expect_near(ur3e_flange_pose(joints(0, 0, 0, 0, kPi / 2, 0)).p, o5 + kD[5] * Vec3(-1, 0, 0), 1e-14);
  expect_near(ur3e_flange_pose(joints(0, 0, 0, 0, -kPi / 2, 0)).p, o5 + kD[5] * Vec3(1, 0, 0), 1e-14);
}

// Wrist 3 only spins the flange about its own axis: position unchanged, orientation rotated.
TEST(Ur3eKinematics, WristThreeSpinsTheFlangeInPlace) {
  const Pose a = ur3e_flange_pose(Vec6::Zero()), b = ur3e_flange_pose(joints(0, 0, 0, 0, 0, kPi / 2));
  expect_near(b.p, a.p, 1e-14);
  expect_near(so3_log(a.R.transpose() * b.R), Vec3(0, 0, kPi / 2), 1e-12);
}

Vec6 random_joints(Rng& rng) {
  Vec6 q;
  for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-kPi, kPi);
  return q;
}

TEST(Ur3eKinematics, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  Rng rng(7);
  const Ur3eKinematics kin(Pose{Vec3(0.01, -0.02, 0.05), so3_exp(Vec3(0.1, 0.2, 0.3))});
  for (int trial = 0; trial < 20; ++trial) {
    const Vec6 q = random_joints(rng);
    const Mat6 J = kin.jacobian(q);
    const Pose x = kin.eef_pose(q);
    Mat6 Jfd;
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Vec6 qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      // Central difference of the world-frame increment (translation; rotation vector).
      Jfd.col(i) = (Pose::delta(x, kin.eef_pose(qp)) - Pose::delta(x, kin.eef_pose(qm))) / (2 * h);
    }
    ASSERT_GT(J.norm(), 0.5);
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-8) << "q = " << q.transpose();
  }
}

TEST(Ur3eKinematics, InverseKinematicsRoundTripsOnRandomPoses) {
  Rng rng(11);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec6 q = random_joints(rng);
    const Pose x = ur3e_flange_pose(q);
    std::array<Vec6, 8> sols;
    const int n = ur3e_ik_all(x, q[5], sols);
    ASSERT_GE(n, 1);
    for (int k = 0; k < n; ++k) {
      const Pose y = ur3e_flange_pose(sols[k]);
      EXPECT_LT((y.p - x.p).norm(), 1e-9);
      EXPECT_LT(so3_log(y.R * x.R.transpose()).norm(), 1e-9);
      ++checked;
    }
    // The nearest branch, referenced at the generating joints, is those joints.
    const auto nearest = ur3e_ik_nearest(x, q);
    ASSERT_TRUE(nearest.has_value());
    EXPECT_LT((*nearest - q).cwiseAbs().maxCoeff(), 1e-8) << q.transpose();
  }
  EXPECT_GT(checked, 200 * 4);  // generic poses have 8 branches
}

TEST(Ur3eKinematics, NearestBranchFollowsTheReferenceAcrossTwoPi) {
  Vec6 q = ur3e::home_joints();
  q[0] = 1.9 * kPi;  // beyond +pi: the nearest representative keeps it there
  q[5] = -1.5 * kPi;
  const auto s = ur3e_ik_nearest(ur3e_flange_pose(q), q);
  ASSERT_TRUE(s.has_value());
  EXPECT_LT((*s - q).cwiseAbs().maxCoeff(), 1e-9);
  // Another branch (elbow flipped) is picked when the reference is near it.
  Vec6 flipped = ur3e::home_joints();
  std::array<Vec6, 8> sols;
  const int n = ur3e_ik_all(ur3e_flange_pose(flipped), flipped[5], sols);
  int other = 0;
  for (int k = 0; k < n; ++k)
    if ((sols[k] - flipped).norm() > 0.5) other = k;
  const auto t = ur3e_ik_nearest(ur3e_flange_pose(flipped), sols[other]);
  ASSERT_TRUE(t.has_value());
  EXPECT_LT((*t - sols[other]).norm(), 1e-9);
  EXPECT_GT((*t - flipped).norm(), 0.5);
}

TEST(Ur3eKinematics, UnreachablePoseHasNoSolution) {
  Pose far = ur3e_flange_pose(ur3e::home_joints());
  far.p = Vec3(0.8, 0.0, 0.2);  // beyond the 0.5 m reach
  std::array<Vec6, 8> sols;
  EXPECT_EQ(ur3e_ik_all(far, 0.0, sols), 0);
  EXPECT_FALSE(ur3e_ik_nearest(far, ur3e::home_joints()).has_value());
}

}  // namespace
}  // namespace needlesteer::robot
