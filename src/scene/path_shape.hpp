#pragma once
#include "core/layers.hpp"
// The trajectory's geometry in the tissue's rest (material) frame, before embedding: a straight
// line or a circular arc starting at the entry point, parameterized by arc length s in
// [0, length] (m).
//   straight: p(s) = e + s d
//   arc:      p(s) = e + R (sin(s/R) d + (1 - cos(s/R)) m),  R = 1 / curvature,
//             d the unit tangent at the entry, m the unit normal (towards the centre), m . d = 0.
#include "core/pose.hpp"

namespace needlesteer::scene {

class PathShape {
 public:
  static PathShape straight(const Vec3& entry, const Vec3& direction, double length);
  /// curvature 0 gives the straight line. `normal` is made orthogonal to `direction`.
  static PathShape arc(const Vec3& entry, const Vec3& direction, const Vec3& normal, double curvature, double length);

  Vec3 point(double s) const;
  /// Unit tangent at s.
  Vec3 tangent(double s) const;
  double length() const { return length_; }
  double curvature() const { return curvature_; }
  const Vec3& entry() const { return entry_; }
  Vec3 end() const { return point(length_); }

 private:
  Vec3 entry_ = Vec3::Zero(), d_ = Vec3::UnitX(), m_ = Vec3::UnitY();
  double curvature_ = 0.0, length_ = 0.0;
};

}  // namespace needlesteer::scene
