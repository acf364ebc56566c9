#include "core/pose.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace needlesteer {

Mat3 so3_exp(const Vec3& w) {
  const double th2 = w.squaredNorm();
  const Mat3 W = skew(w);
  if (th2 < 1e-16) return Mat3::Identity() + W + 0.5 * W * W;  // Taylor, exact to O(th^3)
  const double th = std::sqrt(th2);
  return Mat3::Identity() + (std::sin(th) / th) * W + ((1.0 - std::cos(th)) / th2) * W * W;
}

Vec3 so3_log(const Mat3& R) {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const Vec3 v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(th) axis
  const double th = std::atan2(0.5 * v.norm(), c);                        // acos(c) loses digits near 0 and pi
  if (th < 1e-6) return 0.5 * (1.0 + th * th / 6.0) * v;                  // sin(th)/th ~ 1 - th^2/6
  if (th < M_PI - 1e-4) return (th / (2.0 * std::sin(th))) * v;
  // Near pi: axis from the symmetric part, sym(R) = c I + (1 - c) a a^T (the skew part only
  // gives the sign; left in, it tilts the axis by about pi - th).
  const Mat3 B = (0.5 * (R + R.transpose()) - c * Mat3::Identity()) / (1.0 - c);
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Vec3 a = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
  a.normalize();
  if (a.dot(v) < 0) a = -a;
  return th * a;
}

Mat3 nearest_rotation(const Mat3& A) {
  Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  const Mat3 V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

Mat3 rotation_between(const Vec3& a, const Vec3& b) {
  const Vec3 an = a.normalized(), bn = b.normalized();
  const Vec3 axis = an.cross(bn);
  const double s = axis.norm(), c = an.dot(bn);
  if (s < 1e-12) {
    if (c > 0) return Mat3::Identity();
    // Opposite: rotate pi about any axis normal to a.
    Vec3 n = an.unitOrthogonal();
    return so3_exp(M_PI * n);
  }
  return so3_exp(std::atan2(s, c) * axis / s);
}

}  // namespace needlesteer
