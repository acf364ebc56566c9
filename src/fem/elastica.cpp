#include "fem/elastica.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace needlesteer::fem {
namespace {

// State (theta, theta', x, y) along s in [0, 1] (lengths in units of L).
struct Y {
  double th, k, x, y;
  Y operator+(const Y& o) const { return {th + o.th, k + o.k, x + o.x, y + o.y}; }
  Y operator*(double a) const { return {th * a, k * a, x * a, y * a}; }
};

Y rhs(const Y& u, double alpha) { return {u.k, -alpha * std::cos(u.th), std::cos(u.th), std::sin(u.th)}; }

Y integrate(double alpha, double k0, int steps) {
  Y u{0, k0, 0, 0};
  const double h = 1.0 / steps;
  for (int i = 0; i < steps; ++i) {
    const Y a = rhs(u, alpha), b = rhs(u + a * (0.5 * h), alpha), c = rhs(u + b * (0.5 * h), alpha),
            d = rhs(u + c * h, alpha);
    u = u + (a + b * 2.0 + c * 2.0 + d) * (h / 6.0);
  }
  return u;
}

}  // namespace

ElasticaTip elastica_cantilever_tip(double alpha, int steps) {
  if (!(alpha > 0 && alpha <= 20))
    throw InputError("elastica", "load parameter P L^2/EI must be in (0, 20], got " + std::to_string(alpha));
  if (steps < 10) throw InputError("elastica", "needs at least 10 integration steps");
  // theta'(1) < 0 at k0 = 0 and > 0 at k0 = alpha (|theta''| <= alpha). The first sign change
  // from below is the first-mode (stable) solution; bracket it by a scan, then bisect.
  constexpr int kScan = 64;
  double lo = 0, hi = alpha;
  for (int i = 1; i <= kScan; ++i) {
    const double k = alpha * i / kScan;
    if (integrate(alpha, k, steps).k >= 0) {
      hi = k;
      break;
    }
    lo = k;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * alpha; ++it) {
    const double mid = 0.5 * (lo + hi);
    (integrate(alpha, mid, steps).k < 0 ? lo : hi) = mid;
  }
  const double k0 = 0.5 * (lo + hi);
  const Y u = integrate(alpha, k0, steps);
  return {u.x, u.y, u.th, k0};
}

}  // namespace needlesteer::fem
