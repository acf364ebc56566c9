#include "scene/path_shape.hpp"
#include "core/layers.hpp"

#include <cmath>

#include "core/error.hpp"

namespace needlesteer::scene {

PathShape PathShape::straight(const Vec3& entry, const Vec3& direction, double length) {
  return arc(entry, direction, Vec3::Zero(), 0.0, length);
}

PathShape PathShape::arc(const Vec3& entry, const Vec3& direction, const Vec3& normal, double curvature,
                         double length) {
  if (!(direction.norm() > 0.0)) throw InputError("trajectory", "the entry direction is zero");
  if (!(length > 0.0)) throw InputError("trajectory.length", "must be positive");
  if (!(curvature >= 0.0)) throw InputError("trajectory", "curvature must be non-negative");
  PathShape p;
  p.entry_ = entry;
  p.d_ = direction.normalized();
  p.curvature_ = curvature;
  p.length_ = length;
  if (curvature > 0.0) {
    const Vec3 m = normal - normal.dot(p.d_) * p.d_;
    if (!(m.norm() > 1e-12)) throw InputError("trajectory", "the arc plane normal is parallel to the entry direction");
    p.m_ = m.normalized();
  } else {
    p.m_ = p.d_.unitOrthogonal();
  }
  return p;
}

Vec3 PathShape::point(double s) const {
  if (curvature_ == 0.0) return entry_ + s * d_;
  const double R = 1.0 / curvature_, a = s * curvature_;
  return entry_ + R * (std::sin(a) * d_ + (1.0 - std::cos(a)) * m_);
}

Vec3 PathShape::tangent(double s) const {
  if (curvature_ == 0.0) return d_;
  const double a = s * curvature_;
  return std::cos(a) * d_ + std::sin(a) * m_;
}

}  // namespace needlesteer::scene
