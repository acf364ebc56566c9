#include "report/paired_stats.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace needlesteer::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Continued fraction of I_x(a, b) (modified Lentz), converging fast for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  const auto guard = [](double v) { return std::fabs(v) < kTiny ? kTiny : v; };
  double c = 1.0, d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0)), h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
    d = 1.0 / guard(1.0 + aa * d);
    c = guard(1.0 + aa / c);
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
    d = 1.0 / guard(1.0 + aa * d);
    c = guard(1.0 + aa / c);
    const double step = d * c;
    h *= step;
    if (std::fabs(step - 1.0) < kEps) break;
  }
  return h;
}

// Upper tail P(T > t) for t >= 0, from I_x directly (no 1 - F cancellation in the tail).
double student_t_upper_tail(double t, double dof) {
  return 0.5 * regularized_incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) return kNaN;
  if (x == 0.0 || x == 1.0) return x;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;  // symmetry I_x(a,b) = 1 - I_{1-x}(b,a)
}

double student_t_cdf(double t, double dof) {
  if (std::isnan(t) || !(dof > 0.0)) return kNaN;
  const double upper = student_t_upper_tail(std::fabs(t), dof);
  return t >= 0.0 ? 1.0 - upper : upper;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) return kNaN;
  if (p == 0.5) return 0.0;
  // Bisection on the monotone upper tail: slow but simple and accurate to ~1e-15 relative.
  const double tail = std::min(p, 1.0 - p);
  double lo = 0.0, hi = 1.0;
  while (student_t_upper_tail(hi, dof) > tail && hi < 1e300) lo = hi, hi *= 2.0;
  for (int i = 0; i < 2000 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_upper_tail(mid, dof) > tail ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  return p > 0.5 ? t : -t;
}

MeanCi mean_ci(std::span<const double> d, double level) {
  MeanCi r;
  r.n = static_cast<int>(d.size());
  if (r.n == 0) {
    r.mean = r.sd = r.lo = r.hi = kNaN;
    return r;
  }
  double sum = 0.0;
  for (double x : d) sum += x;
  r.mean = sum / r.n;
  if (r.n < 2) {
    r.sd = r.lo = r.hi = kNaN;
    return r;
  }
  double ss = 0.0;
  for (double x : d) ss += (x - r.mean) * (x - r.mean);
  r.sd = std::sqrt(ss / (r.n - 1));
  const double half = student_t_quantile(0.5 * (1.0 + level), r.n - 1.0) * r.sd / std::sqrt(double(r.n));
  r.lo = r.mean - half;
  r.hi = r.mean + half;
  return r;
}

// Zeros are dropped (Wilcoxon's "wilcox" zero method), tied |d| get average ranks. The p-value is
// exact (the 2^n equally likely sign assignments, counted by dynamic programming over the ranks)
// for n <= 25 nonzero differences without ties and zeros; otherwise the normal approximation
// z = (W+ - n(n+1)/4 -+ 0.5) / sqrt(n(n+1)(2n+1)/24 - sum(t^3 - t)/48), the 0.5 a continuity
// correction towards the mean. That is R's wilcox.test(d) in both regimes, and scipy.stats.wilcoxon(
// d, zero_method="wilcox", correction=True, method="approx") in the normal one. Note scipy's own
// default is correction=False, and its method="auto" cut-off (25, later 50) and its handling of
// small samples with ties or zeros (newer versions: a permutation test) vary by version.
WilcoxonResult wilcoxon_signed_rank(std::span<const double> d) {
  WilcoxonResult r;
  std::vector<double> nz;
  for (double x : d) {
    if (x == 0.0) ++r.zeros;
    else nz.push_back(x);
  }
  r.n = static_cast<int>(nz.size());
  if (r.n == 0) {
    r.z = r.p = kNaN;
    return r;
  }
  std::sort(nz.begin(), nz.end(), [](double a, double b) { return std::fabs(a) < std::fabs(b); });
  double tie_term = 0.0;  // sum over tie groups of t^3 - t
  for (int i = 0; i < r.n;) {
    int j = i;
    while (j + 1 < r.n && std::fabs(nz[j + 1]) == std::fabs(nz[i])) ++j;
    const double rank = 0.5 * (i + j) + 1.0, t = j - i + 1.0;
    if (t > 1) r.ties = true, tie_term += t * t * t - t;
    for (int k = i; k <= j; ++k) (nz[k] > 0 ? r.w_plus : r.w_minus) += rank;
    i = j + 1;
  }
  const double n = r.n;
  if (r.n <= 25 && !r.ties && r.zeros == 0) {
    r.method = WilcoxonMethod::kExact;
    r.z = kNaN;
    const int max_sum = r.n * (r.n + 1) / 2;
    std::vector<double> count(static_cast<size_t>(max_sum) + 1, 0.0);  // sign patterns per W+ (exact in double)
    count[0] = 1.0;
    for (int k = 1; k <= r.n; ++k)
      for (int s = max_sum; s >= k; --s) count[static_cast<size_t>(s)] += count[static_cast<size_t>(s - k)];
    const int w = static_cast<int>(std::min(r.w_plus, r.w_minus));
    double below = 0.0;
    for (int s = 0; s <= w; ++s) below += count[static_cast<size_t>(s)];
    r.p = std::min(1.0, 2.0 * below / std::ldexp(1.0, r.n));
    return r;
  }
  r.method = WilcoxonMethod::kNormal;
  const double mean = n * (n + 1) / 4.0;
  const double var = n * (n + 1) * (2 * n + 1) / 24.0 - tie_term / 48.0;
  const double dev = r.w_plus - mean;
  r.z = (dev - 0.5 * ((dev > 0) - (dev < 0))) / std::sqrt(var);
  r.p = std::min(1.0, std::erfc(std::fabs(r.z) / std::sqrt(2.0)));
  return r;
}

const char* to_string(WilcoxonMethod m) {
  switch (m) {
    case WilcoxonMethod::kExact: return "exact";
    case WilcoxonMethod::kNormal: return "normal";
    case WilcoxonMethod::kNone: return "none";
  }
  return "none";
}

}  // namespace needlesteer::report
