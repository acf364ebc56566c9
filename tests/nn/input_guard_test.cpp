// The out-of-distribution guard: the Mahalanobis distance it computes (one cluster: the exact
// one), its calibration on the validation rows, that it scores training-like inputs low and
// shifted ones high, and that clusters see a gap between two regimes that one Gaussian covers.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "nn/input_guard.hpp"

namespace needlesteer::nn {
namespace {

// Rows of z = A g + m (g standard normal): covariance A A^T, mean m, in n dimensions.
StandardizedRows gaussian_rows(int rows, const Eigen::MatrixXd& a, const Eigen::VectorXd& m, std::uint64_t seed) {
  Rng rng(seed);
  StandardizedRows out(rows, a.rows());
  Eigen::VectorXd g(a.cols());
  for (int r = 0; r < rows; ++r) {
    for (Eigen::Index k = 0; k < g.size(); ++k) g[k] = rng.normal();
    out.row(r) = (a * g + m).cast<float>().transpose();
  }
  return out;
}

struct Correlated {
  Eigen::MatrixXd a{{1.0, 0.0, 0.0}, {0.9, 0.3, 0.0}, {0.0, 0.0, 0.5}};  // z1 follows z0 closely
  Eigen::VectorXd m{{0.2, -0.1, 0.0}};
};

GuardCalibration one_cluster() {
  GuardCalibration cal;
  cal.components = 1;
  return cal;
}

TEST(InputGuard, ScoresTheMahalanobisDistanceOverTheThreshold) {
  const Correlated c;
  const InputGuard g =
      calibrate_guard(gaussian_rows(20000, c.a, c.m, 1), gaussian_rows(5000, c.a, c.m, 2), one_cluster());
  ASSERT_EQ(g.components(), 1);
  const Eigen::VectorXd mean = g.means.row(0).transpose();
  EXPECT_LT((mean - c.m).norm(), 0.03);
  // The exact distance for the exact covariance: d^2 = u^T (A A^T)^-1 u.
  const Eigen::MatrixXd cov = c.a * c.a.transpose();
  for (const Eigen::Vector3d& u : {Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(0, 0, 1)}) {
    const double exact = std::sqrt(u.dot(cov.ldlt().solve(u)));
    EXPECT_NEAR(g.score(mean + u) * g.threshold, exact, 0.03 * exact) << u.transpose();
  }
  // Along the correlation a step costs little, across it much: (1, -1) is 4.5 times further.
  EXPECT_GT(g.score(mean + Eigen::Vector3d(1, -1, 0)), 4.0 * g.score(mean + Eigen::Vector3d(1, 1, 0)));
  EXPECT_EQ(g.score(mean), 0.0);
}

TEST(InputGuard, TheThresholdIsTheMarginTimesTheValidationQuantile) {
  const Correlated c;
  GuardCalibration cal = one_cluster();
  cal.quantile = 0.99;
  cal.margin = 1.0;
  const StandardizedRows validation = gaussian_rows(10000, c.a, c.m, 4);
  const InputGuard g = calibrate_guard(gaussian_rows(20000, c.a, c.m, 3), validation, cal);
  int above = 0;
  for (Eigen::Index r = 0; r < validation.rows(); ++r)
    above += g.score(validation.row(r).transpose().cast<double>()) > 1.0;
  EXPECT_LE(above, 100);  // the quantile: at most 1% of the validation rows above
  EXPECT_GE(above, 95);
  // Of a chi distribution with 3 degrees of freedom the 99% point is 3.37.
  EXPECT_NEAR(g.threshold, 3.37, 0.15);
  cal.margin = 1.5;
  EXPECT_NEAR(calibrate_guard(gaussian_rows(20000, c.a, c.m, 3), validation, cal).threshold, 1.5 * g.threshold, 1e-12);
}

TEST(InputGuard, AComponentTheTrainingNeverVariedScoresHighWhenItMoves) {
  Correlated c;
  c.a(2, 2) = 0.0;  // z2 is always 0 in training
  const InputGuard g =
      calibrate_guard(gaussian_rows(5000, c.a, c.m, 5), gaussian_rows(2000, c.a, c.m, 6), one_cluster());
  const Eigen::VectorXd mean = g.means.row(0).transpose();
  EXPECT_LT(g.score(mean + Eigen::Vector3d(0.5, 0.5, 0.0)), 1.0);
  EXPECT_GT(g.score(mean + Eigen::Vector3d(0.0, 0.0, 0.05)), 5.0);  // the ridge 1e-6: 0.05 is 50 sigma
}

// Two regimes far apart (as the dataset's insertions along the path and from the face normal):
// one Gaussian spans the gap between them and scores its middle as ordinary; clusters find the
// middle far from both, and still score either regime's rows low.
TEST(InputGuard, ClustersSeeTheGapBetweenTwoRegimes) {
  const Eigen::MatrixXd a = 0.2 * Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd left{{-3.0, 0.0, 0.0}}, right{{3.0, 0.0, 0.0}};
  StandardizedRows train(8000, 3), validation(4000, 3);
  train << gaussian_rows(4000, a, left, 11), gaussian_rows(4000, a, right, 12);
  validation << gaussian_rows(2000, a, left, 13), gaussian_rows(2000, a, right, 14);
  const InputGuard one = calibrate_guard(train, validation, one_cluster());
  GuardCalibration cal;
  cal.components = 4;
  const InputGuard four = calibrate_guard(train, validation, cal);
  EXPECT_GE(four.components(), 2);
  const Eigen::Vector3d middle(0.0, 0.0, 0.0);
  EXPECT_LT(one.score(middle), 1.0);   // the single Gaussian: the gap is its centre
  EXPECT_GT(four.score(middle), 2.0);  // 15 standard deviations from either regime
  EXPECT_LT(four.score(left), 0.3);
  EXPECT_LT(four.score(right + Eigen::Vector3d(0.2, -0.2, 0.1)), 1.0);
  // Deterministic: the same rows and seed, the same guard.
  const InputGuard again = calibrate_guard(train, validation, cal);
  EXPECT_EQ(again.means, four.means);
  EXPECT_EQ(again.threshold, four.threshold);
}

TEST(InputGuard, CalibrationRefusesTooFewRowsAndBadSettings) {
  const Correlated c;
  const StandardizedRows few = gaussian_rows(3, c.a, c.m, 7), many = gaussian_rows(50, c.a, c.m, 8);
  EXPECT_THROW(calibrate_guard(few, many, {}), InputError);
  GuardCalibration bad;
  bad.quantile = 1.5;
  EXPECT_THROW(calibrate_guard(many, many, bad), InputError);
  bad = {};
  bad.margin = 0.0;
  EXPECT_THROW(calibrate_guard(many, many, bad), InputError);
}

}  // namespace
}  // namespace needlesteer::nn
