#pragma once
#include "core/layers.hpp"
// "Nice" axis ranges and tick values (1, 2, 5 x 10^k steps; Heckbert, Graphics Gems I, 1990).
#include <string>
#include <vector>

namespace needlesteer::report {

struct Ticks {
  double lo = 0.0, hi = 1.0;  // the axis range, widened to whole ticks
  double step = 0.2;
  std::vector<double> values;  // lo, lo + step, ..., hi
  int decimals = 1;            // digits after the point that show every tick distinctly
};

/// About `target` ticks covering [lo, hi]. A degenerate range is widened around its value.
Ticks nice_ticks(double lo, double hi, int target = 6);
/// Ticks at the powers of ten that cover [lo, hi] (0 < lo <= hi), for a logarithmic axis.
Ticks decade_ticks(double lo, double hi);
/// A tick value as text with `decimals` digits ("0.25", "10", "-0.5"; never "-0").
std::string format_tick(double v, int decimals);
/// The nearest nice number (1, 2, 5 x 10^k) to x > 0: rounded, or the next one up (ceil).
double nice_number(double x, bool round);

}  // namespace needlesteer::report
