#include "fem/beam_element.hpp"
#include "core/layers.hpp"

#include <cmath>

#include "core/error.hpp"

namespace needlesteer::fem {

Mat3 so3_left_jacobian_inverse(const Vec3& theta) {
  const double t2 = theta.squaredNorm();
  const Mat3 W = skew(theta);
  double c;  // 1/t^2 - (1 + cos t) / (2 t sin t), -> 1/12 as t -> 0
  if (t2 < 1e-8) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  return Mat3::Identity() - 0.5 * W + c * W * W;
}

ElementFrame element_frame(const Vec3& xa, const Mat3& Ra, const Vec3& xb, const Mat3& Rb, double l0) {
  ElementFrame f;
  const Vec3 d = xb - xa;
  f.chord = d.norm();
  if (!(f.chord > 1e-9 * l0))
    throw NumericalError("beam element collapsed (chord length " + std::to_string(f.chord) + " m)");
  const Vec3 e1 = d / f.chord;
  const Vec3 q = 0.5 * (Ra.col(1) + Rb.col(1));
  Vec3 e3 = e1.cross(q);
  const double n = e3.norm();
  if (!(n > 1e-6)) throw NumericalError("beam element twisted or bent by 90 degrees (frame undefined)");
  e3 /= n;
  f.R.col(0) = e1;
  f.R.col(1) = e3.cross(e1);
  f.R.col(2) = e3;
  f.theta_a = so3_log(f.R.transpose() * Ra);
  f.theta_b = so3_log(f.R.transpose() * Rb);
  return f;
}

ElementJacobians element_jacobians(const ElementFrame& f, const Mat3& Ra, const Mat3& Rb) {
  const Vec3 e1 = f.R.col(0), e2 = f.R.col(1), e3 = f.R.col(2);
  const Vec3 qa = Ra.col(1), qb = Rb.col(1), q = 0.5 * (qa + qb);
  const double n = e1.cross(q).norm(), l = f.chord, qe1 = q.dot(e1);
  // Frame spin components on (e1, e2, e3); see the header for the element frame definition.
  Mat3x12 S = Mat3x12::Zero();
  S.block<1, 3>(0, 0) = (qe1 / (n * l)) * e3.transpose();
  S.block<1, 3>(0, 3) = (0.5 / n) * qa.cross(e3).transpose();
  S.block<1, 3>(0, 6) = -(qe1 / (n * l)) * e3.transpose();
  S.block<1, 3>(0, 9) = (0.5 / n) * qb.cross(e3).transpose();
  S.block<1, 3>(1, 0) = e3.transpose() / l;
  S.block<1, 3>(1, 6) = -e3.transpose() / l;
  S.block<1, 3>(2, 0) = -e2.transpose() / l;
  S.block<1, 3>(2, 6) = e2.transpose() / l;

  ElementJacobians j;
  j.spin = f.R * S;
  j.B.setZero();
  j.B.block<1, 3>(0, 0) = -e1.transpose();
  j.B.block<1, 3>(0, 6) = e1.transpose();
  // dtheta = Jl^-1(theta) Re^T (dr_node - spin p)
  Mat3x12 ra = -S, rb = -S;
  ra.block<3, 3>(0, 3) += f.R.transpose();
  rb.block<3, 3>(0, 9) += f.R.transpose();
  j.B.block<3, 12>(1, 0) = so3_left_jacobian_inverse(f.theta_a) * ra;
  j.B.block<3, 12>(4, 0) = so3_left_jacobian_inverse(f.theta_b) * rb;
  return j;
}

Eigen::Matrix<double, 7, 1> deformation(const ElementFrame& f, double l0) {
  Eigen::Matrix<double, 7, 1> d;
  d << f.chord - l0, f.theta_a, f.theta_b;
  return d;
}

Vec12 element_force(const BeamModel& model, const ElementFrame& frame, const ElementJacobians& jac) {
  const Eigen::Matrix<double, 7, 1> fd = model.deformational_stiffness() * deformation(frame, model.element_length());
  return -(jac.B.transpose() * fd);
}

}  // namespace needlesteer::fem
