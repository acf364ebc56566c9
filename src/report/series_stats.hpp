#pragma once
#include "core/layers.hpp"
// Statistics of stored series: resampling onto a common time axis (linear interpolation),
// mean and spread per time, and the five-number summary of box plots.
#include <span>
#include <vector>

namespace needlesteer::report {

/// Value of the piecewise-linear series (t, y) at time `at`; NaN outside [t.front(), t.back()]
/// or for an empty series. `t` is increasing (s).
double interpolate(std::span<const double> t, std::span<const double> y, double at);

/// A common time axis 0..t_end with spacing close to `spacing` (at most `max_points` points).
std::vector<double> time_grid(double t_end, double spacing, int max_points = 1000);

struct MeanSpread {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1); 0 for n == 1
  int n = 0;        // values that were finite
};

/// Mean and sample standard deviation of the finite values (NaN ignored). n == 0: NaN, NaN.
MeanSpread mean_spread(std::span<const double> values);

/// Quantile q in [0, 1] of sorted values, linear between order statistics (R type 7, numpy's
/// default). `sorted` is non-empty.
double quantile_sorted(std::span<const double> sorted, double q);

struct BoxStats {
  int n = 0;
  double mean = 0.0, sd = 0.0;
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0;
  double whisker_lo = 0.0, whisker_hi = 0.0;  // Tukey: furthest data within 1.5 IQR of the box
  std::vector<double> outliers;               // values beyond the whiskers
};

/// Box-plot statistics of the finite values (NaN ignored). n == 0: all NaN.
BoxStats box_stats(std::vector<double> values);

}  // namespace needlesteer::report
