#include "control/objectives.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace needlesteer::control {

Vec8 Objectives::vector() const {
  Vec8 v;
  v << e_p, theta1, theta2, e_rcm;
  return v;
}

double robust_angle(const Vec3& a, const Vec3& b) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0) || !(nb > 0.0)) return 0.0;
  // atan2 of |a x b| and a . b is accurate near 0 and pi where acos is ill-conditioned.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Vec3 closest_point_on_polyline(std::span<const Vec3> nodes, const Vec3& x, double* abscissa) {
  NS_CHECK(!nodes.empty(), "closest_point_on_polyline: empty polyline");
  Vec3 best = nodes[0];
  double best_d2 = (x - best).squaredNorm(), best_s = 0.0, s0 = 0.0;
  for (size_t i = 0; i + 1 < nodes.size(); ++i) {
    const Vec3 a = nodes[i], ab = nodes[i + 1] - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec3 p = a + u * ab;
    const double d2 = (x - p).squaredNorm();
    const double len = std::sqrt(len2);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = p;
      best_s = s0 + u * len;
    }
    s0 += len;
  }
  if (abscissa) *abscissa = best_s;
  return best;
}

Objectives compute_objectives(const ObjectiveInputs& in) {
  NS_CHECK(in.needle.size() >= 2, "compute_objectives: the needle needs at least 2 nodes");
  Objectives o;
  const Vec3& base = in.needle.front();
  const Vec3& tip = in.needle.back();
  o.e_p = in.target - tip;
  o.theta1 = robust_angle(in.target_tangent, in.tip_direction);
  o.theta2 = robust_angle(in.entry_point - base, in.base_direction);
  o.e_rcm = in.entry_point - closest_point_on_polyline(in.needle, in.entry_point);
  return o;
}

Vec8 weighted_objectives(const Objectives& o, const ObjectiveWeights& w) {
  Vec8 e;
  e << w.position * o.e_p, w.theta1 * o.theta1, w.theta2 * o.theta2, weighted_rcm(o.e_rcm, w);
  return e;
}

Vec3 weighted_rcm(const Vec3& e_rcm, const ObjectiveWeights& w) {
  if (!(w.rcm_radius > 0.0)) return w.rcm * e_rcm;
  return w.rcm * (1.0 + e_rcm.squaredNorm() / (w.rcm_radius * w.rcm_radius)) * e_rcm;
}

Mat3 weighted_rcm_derivative(const Vec3& e_rcm, const ObjectiveWeights& w) {
  if (!(w.rcm_radius > 0.0)) return w.rcm * Mat3::Identity();
  const double r2 = w.rcm_radius * w.rcm_radius;
  return w.rcm * ((1.0 + e_rcm.squaredNorm() / r2) * Mat3::Identity() + (2.0 / r2) * e_rcm * e_rcm.transpose());
}

}  // namespace needlesteer::control
