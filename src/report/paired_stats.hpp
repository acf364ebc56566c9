#pragma once
#include "core/layers.hpp"
// Statistics of paired differences d_i = a_i - b_i: Student's t quantile (for the confidence
// interval of the mean difference) and the two-sided Wilcoxon signed-rank test. Pure functions,
// no database, so they can be checked against hand computations.
#include <span>

namespace needlesteer::report {

/// Regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double regularized_incomplete_beta(double a, double b, double x);

/// P(T <= t) for Student's t with `dof` > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

/// The p-quantile of Student's t with `dof` > 0 degrees of freedom, p in (0, 1); NaN outside.
double student_t_quantile(double p, double dof);

struct MeanCi {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;            // sample standard deviation (n - 1)
  double lo = 0.0, hi = 0.0;  // mean -+ t_{(1+level)/2, n-1} sd / sqrt(n); NaN for n < 2
};

/// Mean of `d` with its Student-t confidence interval at `level` (0.95: 95%). n == 0: all NaN.
MeanCi mean_ci(std::span<const double> d, double level = 0.95);

enum class WilcoxonMethod {
  kNone,    // no nonzero difference: no test (p NaN)
  kExact,   // exact null distribution of W+ (n <= 25, no ties, no zeros)
  kNormal,  // normal approximation, tie-corrected variance, continuity correction
};

struct WilcoxonResult {
  int n = 0;                           // nonzero differences (the ones ranked)
  int zeros = 0;                       // zero differences, dropped
  bool ties = false;                   // some |d| share a rank (average ranks used)
  double w_plus = 0.0, w_minus = 0.0;  // rank sums of the positive and negative differences
  double z = 0.0;                      // normal approximation's statistic (NaN for the exact method)
  double p = 0.0;                      // two-sided p-value
  WilcoxonMethod method = WilcoxonMethod::kNone;
};

/// Two-sided Wilcoxon signed-rank test of "the differences are symmetric about 0".
WilcoxonResult wilcoxon_signed_rank(std::span<const double> d);

const char* to_string(WilcoxonMethod m);

}  // namespace needlesteer::report
