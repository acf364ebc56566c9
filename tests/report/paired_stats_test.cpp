// Paired statistics against hand computations: Student-t quantiles (tables and closed forms), the
// mean difference's confidence interval, and the Wilcoxon signed-rank test (exact by enumerating
// the sign patterns here, normal approximation with ties and zeros worked out in the comments).
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "report/paired_stats.hpp"

namespace needlesteer::report {
namespace {

TEST(PairedStats, IncompleteBetaClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(regularized_incomplete_beta(1.0, 1.0, x), x, 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(3.0, 1.0, x), x * x * x, 1e-14);                     // x^a
    EXPECT_NEAR(regularized_incomplete_beta(1.0, 2.5, x), 1.0 - std::pow(1.0 - x, 2.5), 1e-14);  // 1-(1-x)^b
  }
  EXPECT_NEAR(regularized_incomplete_beta(7.5, 7.5, 0.5), 0.5, 1e-14);  // symmetric
  // I_x(1/2, 1/2) = (2/pi) asin(sqrt(x)).
  EXPECT_NEAR(regularized_incomplete_beta(0.5, 0.5, 0.2), 2.0 / std::numbers::pi * std::asin(std::sqrt(0.2)), 1e-14);
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(0.0, 1.0, 0.5)));
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1.0, 1.0, 1.5)));
}

TEST(PairedStats, StudentTQuantilesMatchTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062047, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 5), 2.5705818, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0422725, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 199), 1.9719565, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.995, 10), 3.1692727, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.025, 5), -2.5705818, 1e-6);  // symmetric
  EXPECT_EQ(student_t_quantile(0.5, 3), 0.0);
}

TEST(PairedStats, StudentTQuantilesMatchClosedForms) {
  for (double p : {0.6, 0.9, 0.975, 0.999, 0.9999, 0.1, 0.001}) {
    // 1 dof (Cauchy): tan(pi (p - 1/2)); 2 dof: (2p - 1) / sqrt(2 p (1 - p)).
    const double t1 = std::tan(std::numbers::pi * (p - 0.5));
    const double t2 = (2 * p - 1) / std::sqrt(2 * p * (1 - p));
    EXPECT_NEAR(student_t_quantile(p, 1), t1, 1e-10 * std::fabs(t1)) << p;
    EXPECT_NEAR(student_t_quantile(p, 2), t2, 1e-10 * std::fabs(t2)) << p;
    EXPECT_NEAR(student_t_cdf(student_t_quantile(p, 17), 17), p, 1e-12) << p;
  }
  // Many dof: close to the normal quantile 1.959964.
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.9599640, 1e-5);
  EXPECT_TRUE(std::isnan(student_t_quantile(0.0, 3)));
  EXPECT_TRUE(std::isnan(student_t_quantile(1.0, 3)));
  EXPECT_TRUE(std::isnan(student_t_quantile(0.9, 0)));
}

TEST(PairedStats, MeanConfidenceIntervalByHand) {
  // d = {1.5, -0.5, 2, 3, -1, 2.5}: sum 7.5, mean 1.25; squared deviations 0.0625 + 3.0625 +
  // 0.5625 + 3.0625 + 5.0625 + 1.5625 = 13.375, variance 13.375 / 5 = 2.675, sd 1.6355427;
  // half width t_{0.975,5} sd / sqrt(6) = 2.5705818 * 0.6677075 = 1.7163968.
  const std::vector<double> d{1.5, -0.5, 2.0, 3.0, -1.0, 2.5};
  const MeanCi ci = mean_ci(d);
  EXPECT_EQ(ci.n, 6);
  EXPECT_DOUBLE_EQ(ci.mean, 1.25);
  EXPECT_NEAR(ci.sd, std::sqrt(2.675), 1e-14);
  EXPECT_NEAR(ci.lo, 1.25 - 1.7163968, 1e-6);
  EXPECT_NEAR(ci.hi, 1.25 + 1.7163968, 1e-6);
  const MeanCi one = mean_ci(std::vector<double>{0.5});
  EXPECT_DOUBLE_EQ(one.mean, 0.5);
  EXPECT_TRUE(std::isnan(one.sd) && std::isnan(one.lo) && std::isnan(one.hi));
  EXPECT_TRUE(std::isnan(mean_ci(std::vector<double>{}).mean));
}

// Two-sided exact p by brute force: the share of the 2^n sign patterns over the ranks whose W+ is
// at least as far from n(n+1)/4 as the observed one.
double enumerated_p(const std::vector<double>& ranks, double w_observed) {
  const int n = static_cast<int>(ranks.size());
  double total = 0;
  for (double r : ranks) total += r;
  const double mean = total / 2;
  int extreme = 0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    double w = 0;
    for (int i = 0; i < n; ++i)
      if (mask & (1u << i)) w += ranks[static_cast<size_t>(i)];
    if (std::fabs(w - mean) >= std::fabs(w_observed - mean) - 1e-9) ++extreme;
  }
  return extreme / std::ldexp(1.0, n);
}

// The bookkeeping of a signed-rank result: method, sample size after zeros, zeros, ties, W+ and W-.
void expect_ranks(const WilcoxonResult& w, WilcoxonMethod method, int n, int zeros, bool ties, double w_plus,
                  double w_minus) {
  EXPECT_EQ(w.method, method);
  EXPECT_EQ(w.n, n);
  EXPECT_EQ(w.zeros, zeros);
  EXPECT_EQ(w.ties, ties);
  EXPECT_DOUBLE_EQ(w.w_plus, w_plus);
  EXPECT_DOUBLE_EQ(w.w_minus, w_minus);
}

TEST(PairedStats, WilcoxonExactSmallSample) {
  // |d| = 0.3, 0.1, 0.7, 1.1, 0.9, 0.45 -> ranks 2, 1, 4, 6, 5, 3; negatives -0.1 (1) and
  // -0.45 (3): W- = 4, W+ = 17. Sums <= 4 of distinct ranks: {}, 1, 2, 3, 4, 1+2, 1+3: 7 of 64,
  // two-sided p = 14/64 = 0.21875.
  const std::vector<double> d{0.3, -0.1, 0.7, 1.1, 0.9, -0.45};
  const WilcoxonResult w = wilcoxon_signed_rank(d);
  expect_ranks(w, WilcoxonMethod::kExact, 6, 0, false, 17.0, 4.0);
  EXPECT_NEAR(enumerated_p({2, 1, 4, 6, 5, 3}, 17.0), 14.0 / 64.0, 1e-15);
  EXPECT_NEAR(w.p, 14.0 / 64.0, 1e-15);
  EXPECT_TRUE(std::isnan(w.z));

  // The CI sample: ranks of |d| 3, 1, 4, 6, 2, 5; W- = 1 + 2 = 3, W+ = 18; sums <= 3: {}, 1, 2, 3,
  // 1+2: p = 10/64.
  const WilcoxonResult w2 = wilcoxon_signed_rank(std::vector<double>{1.5, -0.5, 2.0, 3.0, -1.0, 2.5});
  EXPECT_DOUBLE_EQ(w2.w_plus, 18.0);
  EXPECT_DOUBLE_EQ(w2.w_minus, 3.0);
  EXPECT_NEAR(w2.p, 10.0 / 64.0, 1e-15);
}

TEST(PairedStats, WilcoxonExactAgreesWithEnumeration) {
  // d_i = +-i with a fixed sign pattern: rank i is |d_i|.
  for (int n : {1, 5, 12, 18}) {
    std::vector<double> d, ranks;
    double w_plus = 0;
    for (int i = 1; i <= n; ++i) {
      const bool negative = (i * 7) % 5 < 2;
      d.push_back(negative ? -i : i);
      ranks.push_back(i);
      if (!negative) w_plus += i;
    }
    const WilcoxonResult w = wilcoxon_signed_rank(d);
    EXPECT_EQ(w.method, WilcoxonMethod::kExact) << n;
    EXPECT_DOUBLE_EQ(w.w_plus, w_plus) << n;
    EXPECT_NEAR(w.p, enumerated_p(ranks, w_plus), 1e-14) << n;
  }
  EXPECT_DOUBLE_EQ(wilcoxon_signed_rank(std::vector<double>{2.0}).p, 1.0);  // n = 1: 2 * 1/2
}

TEST(PairedStats, WilcoxonNormalApproximationWithTiesAndZeros) {
  // d = {0, 0, 1, -1, 2, 2, 2, -3, 4, 5}: the two zeros are dropped, n = 8. |d| = 1, 1 -> ranks
  // 1.5, 1.5; 2, 2, 2 -> 4, 4, 4; 3 -> 6; 4 -> 7; 5 -> 8. W+ = 1.5 + 3 * 4 + 7 + 8 = 28.5,
  // W- = 1.5 + 6 = 7.5. Mean n(n+1)/4 = 18. Variance n(n+1)(2n+1)/24 = 51 less the ties'
  // sum(t^3 - t)/48 = ((8 - 2) + (27 - 3))/48 = 0.625: 50.375. Continuity correction:
  // z = (28.5 - 18 - 0.5)/sqrt(50.375) = 1.40893991, p = erfc(z/sqrt 2) = 0.15885294.
  const std::vector<double> d{0, 0, 1, -1, 2, 2, 2, -3, 4, 5};
  const WilcoxonResult w = wilcoxon_signed_rank(d);
  expect_ranks(w, WilcoxonMethod::kNormal, 8, 2, true, 28.5, 7.5);
  EXPECT_NEAR(w.z, 10.0 / std::sqrt(50.375), 1e-12);
  EXPECT_NEAR(w.z, 1.40893991, 1e-8);
  EXPECT_NEAR(w.p, 0.15885294, 1e-8);
  // Mirrored data: W+ and W- swap, z changes sign, same p.
  std::vector<double> m;
  for (double x : d) m.push_back(-x);
  const WilcoxonResult wm = wilcoxon_signed_rank(m);
  EXPECT_DOUBLE_EQ(wm.w_plus, 7.5);
  EXPECT_NEAR(wm.z, -w.z, 1e-12);
  EXPECT_NEAR(wm.p, w.p, 1e-12);
}

TEST(PairedStats, WilcoxonChoosesMethodBySampleAndNoneWithoutDifferences) {
  std::vector<double> d;
  for (int i = 1; i <= 26; ++i) d.push_back(i % 3 ? i : -i);
  EXPECT_EQ(wilcoxon_signed_rank(d).method, WilcoxonMethod::kNormal);  // n = 26
  d.pop_back();
  EXPECT_EQ(wilcoxon_signed_rank(d).method, WilcoxonMethod::kExact);  // n = 25
  d.push_back(0.0);
  EXPECT_EQ(wilcoxon_signed_rank(d).method, WilcoxonMethod::kNormal);  // a zero
  // Normal approximation without ties: n = 26, d_i = +-i, the negatives 3, 6, ..., 24 sum to 108:
  // W+ = 351 - 108 = 243, mean 26 * 27 / 4 = 175.5, variance 26 * 27 * 53 / 24 = 1550.25.
  std::vector<double> e;
  for (int i = 1; i <= 26; ++i) e.push_back(i % 3 ? i : -i);
  const WilcoxonResult we = wilcoxon_signed_rank(e);
  EXPECT_DOUBLE_EQ(we.w_plus, 243.0);
  EXPECT_NEAR(we.z, (243.0 - 175.5 - 0.5) / std::sqrt(1550.25), 1e-12);
  const WilcoxonResult none = wilcoxon_signed_rank(std::vector<double>{0.0, 0.0});
  EXPECT_EQ(none.method, WilcoxonMethod::kNone);
  EXPECT_EQ(none.zeros, 2);
  EXPECT_TRUE(std::isnan(none.p));
}

}  // namespace
}  // namespace needlesteer::report
