#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <Eigen/Eigenvalues>

#include "core/error.hpp"
#include "fem/tet_element.hpp"

namespace needlesteer::fem {
namespace {

const std::array<Vec3, 4> kRest{Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0.012, 0), Vec3(0.001, 0.002, 0.009)};

TEST(TetElement, PolarRotationOfRotatedStretch) {
  Mat3 S;
  S << 1.3, 0.1, 0.05, 0.1, 0.8, -0.2, 0.05, -0.2, 1.1;  // symmetric positive definite
  ASSERT_GT(S.determinant(), 0);
  const Mat3 Q = so3_exp(Vec3(0.3, -2.0, 1.2));
  const Mat3 R = polar_rotation(Q * S);
  EXPECT_LT((R - Q).norm(), 1e-13);
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-14);
  EXPECT_LT((polar_rotation(Q) - Q).norm(), 1e-15);
}

// The tissue's strains: the iteration stops one step after an update below 1e-4 and must still
// land on R to machine precision (the step's results must not move with the stopping rule).
TEST(TetElement, PolarRotationIsExactAtTissueStrains) {
  Mat3 D;
  D << 0.6, 0.3, -0.2, 0.3, -0.9, 0.4, -0.2, 0.4, 0.5;  // symmetric strain direction
  const Mat3 Q = so3_exp(Vec3(-1.1, 0.4, 0.7));
  for (double strain : {0.3, 0.1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-9}) {
    const Mat3 R = polar_rotation(Q * (Mat3::Identity() + strain * D));
    EXPECT_LT((R - Q).norm(), 2e-15) << strain;
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 2e-15) << strain;
  }
}

TEST(TetElement, InvertedDeformationIsNumericalError) {
  Mat3 F = Mat3::Identity();
  F(2, 2) = -0.5;
  EXPECT_THROW(polar_rotation(F), NumericalError);
  std::array<Vec3, 4> flat = kRest;
  flat[3].z() = 0;
  EXPECT_THROW(make_tet_rest(flat, 1e4, 0.3), NumericalError);
}

TEST(TetElement, RestStiffnessIsSymmetricPsdWithRigidNullSpace) {
  const TetRest r = make_tet_rest(kRest, 1e4, 0.45);
  EXPECT_NEAR(r.volume, (kRest[1] - kRest[0]).cross(kRest[2] - kRest[0]).dot(kRest[3] - kRest[0]) / 6, 1e-18);
  EXPECT_LT((r.K0 - r.K0.transpose()).norm(), 1e-12 * r.K0.norm());
  const Eigen::SelfAdjointEigenSolver<Mat12> eig(r.K0);
  const auto& ev = eig.eigenvalues();
  // 6 rigid modes (3 translations + 3 infinitesimal rotations), 6 positive deformation modes.
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(ev[i]), 1e-10 * ev[11]);
  for (int i = 6; i < 12; ++i) EXPECT_GT(ev[i], 1e-6 * ev[11]);
  EXPECT_GT(ev[11], 0);
}

TEST(TetElement, DeformationGradientOfAffineMap) {
  const TetRest r = make_tet_rest(kRest, 1e4, 0.3);
  Mat3 G;
  G << 1.1, 0.2, 0, -0.1, 0.9, 0.3, 0.05, 0, 1.2;
  std::array<Vec3, 4> x;
  for (int a = 0; a < 4; ++a) x[a] = G * kRest[a] + Vec3(1, 2, 3);
  EXPECT_LT((deformation_gradient(r, x) - G).norm(), 1e-12);
}

}  // namespace
}  // namespace needlesteer::fem
