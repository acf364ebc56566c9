#pragma once
// Rigid transforms and rotations. Conventions used everywhere:
//  - Pose{p, R} maps a point from the local (body) frame to the world frame: x_w = R x_l + p.
//  - A 6-vector "twist" or pose increment is (dx, dy, dz, rx, ry, rz): a translation (m) and a
//    rotation vector (rad, axis * angle), both expressed in the world frame.
//  - A pose as 6 numbers (the paper's X = (x, y, z, rx, ry, rz)) is position + rotation vector
//    of R (so3_log).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace needlesteer {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Skew-symmetric matrix [w]x with [w]x v = w x v.
inline Mat3 skew(const Vec3& w) {
  Mat3 S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

/// Rotation matrix of a rotation vector (Rodrigues), exact for all angles.
Mat3 so3_exp(const Vec3& w);
/// Rotation vector of a rotation matrix, angle in [0, pi]; robust near 0 and pi.
Vec3 so3_log(const Mat3& R);
/// Nearest rotation to a 3x3 matrix (polar decomposition through SVD, det +1).
Mat3 nearest_rotation(const Mat3& A);
/// Rotation that takes unit vector a onto unit vector b with the smallest angle.
Mat3 rotation_between(const Vec3& a, const Vec3& b);

struct Pose {
  Vec3 p = Vec3::Zero();
  Mat3 R = Mat3::Identity();

  static Pose identity() { return {}; }
  /// Pose from (x, y, z, rx, ry, rz).
  static Pose from_vector(const Vec6& v) { return {v.head<3>(), so3_exp(v.tail<3>())}; }
  Vec6 to_vector() const {
    Vec6 v;
    v << p, so3_log(R);
    return v;
  }
  Vec3 apply(const Vec3& x) const { return R * x + p; }
  Pose operator*(const Pose& o) const { return {R * o.p + p, R * o.R}; }
  Pose inverse() const { return {-(R.transpose() * p), R.transpose()}; }
  /// This pose moved by a world-frame increment (dp, dr): p + dp, exp(dr) R.
  Pose moved_by(const Vec6& d) const { return {p + d.head<3>(), so3_exp(d.tail<3>()) * R}; }
  /// The world-frame increment that takes `from` to `to` (inverse of moved_by).
  static Vec6 delta(const Pose& from, const Pose& to) {
    Vec6 d;
    d << to.p - from.p, so3_log(to.R * from.R.transpose());
    return d;
  }
};

}  // namespace needlesteer
