// SO(3)/SE(3) helpers: exp/log round trips for all angles (incl. near 0 and pi), poses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/pose.hpp"
#include "core/rng.hpp"

namespace needlesteer {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 random_unit(Rng& r) {
  Vec3 v(r.normal(), r.normal(), r.normal());
  return v.normalized();
}

bool is_rotation(const Mat3& R) {
  return (R.transpose() * R - Mat3::Identity()).norm() < 1e-12 && std::abs(R.determinant() - 1.0) < 1e-12;
}

TEST(Pose, ExpMatchesAngleAxis) {
  Rng r(1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 axis = random_unit(r);
    const double angle = r.uniform(0.0, kPi);
    const Mat3 R = so3_exp(angle * axis);
    EXPECT_TRUE(is_rotation(R));
    EXPECT_LT((R - Eigen::AngleAxisd(angle, axis).toRotationMatrix()).norm(), 1e-12);
  }
}

TEST(Pose, LogInvertsExpForAllAngles) {
  Rng r(2);
  const double angles[] = {0.0, 1e-12, 1e-9, 1e-7,       1e-6,       1e-5,       1e-3,       0.1,
                           1.0, 2.0,   3.0,  kPi - 1e-3, kPi - 1e-4, kPi - 1e-5, kPi - 1e-7, kPi - 1e-9};
  for (const double angle : angles) {
    for (int i = 0; i < 20; ++i) {
      const Vec3 w = angle * random_unit(r);
      const Vec3 back = so3_log(so3_exp(w));
      // Near pi the axis comes from the symmetric part, a little less exact than elsewhere.
      const double tol = angle > 3.0 ? 1e-8 : 1e-10;
      EXPECT_LT((back - w).norm(), tol * std::max(1.0, angle)) << "angle " << angle;
      EXPECT_LT((so3_exp(back) - so3_exp(w)).norm(), 1e-9) << "angle " << angle;
    }
  }
}

TEST(Pose, LogAtExactlyPiGivesAnAngleOfPi) {
  const Vec3 axes[] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(1, 1, 0).normalized()};
  for (const Vec3& axis : axes) {
    const Mat3 R = Eigen::AngleAxisd(kPi, axis).toRotationMatrix();
    const Vec3 w = so3_log(R);
    EXPECT_NEAR(w.norm(), kPi, 1e-9);
    EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-9);
    EXPECT_LT((so3_exp(w) - R).norm(), 1e-9);
  }
}

TEST(Pose, LogAngleIsInZeroPi) {
  Rng r(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3 w = r.uniform(kPi, 2 * kPi - 0.01) * random_unit(r);  // wraps around
    const Vec3 back = so3_log(so3_exp(w));
    EXPECT_LE(back.norm(), kPi + 1e-12);
    EXPECT_LT((so3_exp(back) - so3_exp(w)).norm(), 1e-10);
  }
}

TEST(Pose, NearestRotationAndRotationBetween) {
  Rng r(4);
  const Mat3 R = so3_exp(Vec3(0.3, -0.2, 1.1));
  Mat3 noisy = R;
  noisy(0, 1) += 1e-3;
  EXPECT_TRUE(is_rotation(nearest_rotation(noisy)));
  EXPECT_LT((nearest_rotation(noisy) - R).norm(), 2e-3);
  EXPECT_LT((nearest_rotation(2.0 * R) - R).norm(), 1e-12);
  for (int i = 0; i < 50; ++i) {
    const Vec3 a = random_unit(r), b = random_unit(r);
    const Mat3 Q = rotation_between(a, b);
    EXPECT_TRUE(is_rotation(Q));
    EXPECT_LT((Q * a - b).norm(), 1e-12);
    EXPECT_NEAR(so3_log(Q).norm(), std::acos(std::clamp(a.dot(b), -1.0, 1.0)), 1e-9);  // smallest angle
  }
  const Mat3 flip = rotation_between(Vec3::UnitX(), -Vec3::UnitX());
  EXPECT_LT((flip * Vec3::UnitX() + Vec3::UnitX()).norm(), 1e-12);
  EXPECT_LT((rotation_between(Vec3::UnitZ(), Vec3::UnitZ()) - Mat3::Identity()).norm(), 1e-15);
}

TEST(Pose, ComposeInverseAndDelta) {
  Vec6 v;
  v << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  const Pose P = Pose::from_vector(v);
  EXPECT_LT((P.to_vector() - v).norm(), 1e-12);
  const Pose I = P * P.inverse();
  EXPECT_LT(I.p.norm(), 1e-12);
  EXPECT_LT((I.R - Mat3::Identity()).norm(), 1e-12);
  const Vec3 x(1, 2, 3);
  EXPECT_LT((P.inverse().apply(P.apply(x)) - x).norm(), 1e-12);
  Vec6 d;
  d << 0.01, 0.02, -0.03, 0.05, 0.0, -0.02;
  const Pose Q = P.moved_by(d);
  EXPECT_LT((Pose::delta(P, Q) - d).norm(), 1e-12);
  EXPECT_LT((skew(Vec3(1, 2, 3)) * x - Vec3(1, 2, 3).cross(x)).norm(), 1e-15);
}

}  // namespace
}  // namespace needlesteer
