#include "report/series_stats.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace needlesteer::report {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double interpolate(std::span<const double> t, std::span<const double> y, double at) {
  if (t.empty() || !(at >= t.front()) || !(at <= t.back())) return kNaN;
  const auto it = std::lower_bound(t.begin(), t.end(), at);
  const auto i = static_cast<size_t>(it - t.begin());
  if (t[i] == at || i == 0) return y[i];
  const double w = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

std::vector<double> time_grid(double t_end, double spacing, int max_points) {
  if (!(t_end > 0.0)) return {0.0};
  int n = spacing > 0.0 ? static_cast<int>(std::lround(t_end / spacing)) + 1 : max_points;
  n = std::clamp(n, 2, max_points);
  std::vector<double> g(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) g[static_cast<size_t>(i)] = t_end * i / (n - 1);
  return g;
}

MeanSpread mean_spread(std::span<const double> values) {
  MeanSpread r;
  double sum = 0.0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++r.n;
  if (r.n == 0) return {kNaN, kNaN, 0};
  r.mean = sum / r.n;
  double ss = 0.0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - r.mean) * (v - r.mean);
  r.sd = r.n > 1 ? std::sqrt(ss / (r.n - 1)) : 0.0;
  return r;
}

double quantile_sorted(std::span<const double> sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

BoxStats box_stats(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  BoxStats b;
  if (values.empty()) {
    b.mean = b.sd = b.min = b.q1 = b.median = b.q3 = b.max = b.whisker_lo = b.whisker_hi = kNaN;
    return b;
  }
  std::sort(values.begin(), values.end());
  const MeanSpread ms = mean_spread(values);
  b.n = ms.n;
  b.mean = ms.mean;
  b.sd = ms.sd;
  b.min = values.front();
  b.max = values.back();
  b.q1 = quantile_sorted(values, 0.25);
  b.median = quantile_sorted(values, 0.5);
  b.q3 = quantile_sorted(values, 0.75);
  const double iqr = b.q3 - b.q1;
  const double lo_fence = b.q1 - 1.5 * iqr, hi_fence = b.q3 + 1.5 * iqr;
  b.whisker_lo = b.q1;
  b.whisker_hi = b.q3;
  for (double v : values) {
    if (v < lo_fence || v > hi_fence) {
      b.outliers.push_back(v);
    } else {
      b.whisker_lo = std::min(b.whisker_lo, v);
      b.whisker_hi = std::max(b.whisker_hi, v);
    }
  }
  return b;
}

}  // namespace needlesteer::report
