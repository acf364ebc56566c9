#pragma once
#include "core/layers.hpp"
// The prepared step as an affine map of the needle-base increment and the constraint forces,
// for controllers that solve in constraint space (obj-constraint, Baksic 2020).
//
// With u (6: m, rad) the world increment of the base end pose over the nominal one given to
// prepare() (delta(base, base_end) = delta(base, nominal) + u) and lambda (m) N the constraint
// forces, one finish() is exactly
//   dq     = dq0 + Qd u + Ql lambda        needle node increments over the step
//   g_free = g0 + B u                      free gaps (the problem's W is unchanged by u)
//   g      = g_free + W lambda             gaps after the correction
// where dq (6 n) holds per node (dx (m), rotation vector (rad)): x_i += dx_i, R_i = exp(r_i) R_i,
// node 0 being the base. The tissue side of the correction is in W.
#include <Eigen/Core>

namespace needlesteer::sim {

struct StepLinearization {
  Eigen::VectorXd dq0;                          // (6 n) m, rad
  Eigen::Matrix<double, Eigen::Dynamic, 6> Qd;  // (6 n x 6)
  Eigen::MatrixXd Ql;                           // (6 n x m) m/N, rad/N
  Eigen::VectorXd g0;                           // (m) m
  Eigen::Matrix<double, Eigen::Dynamic, 6> B;   // (m x 6)
};

}  // namespace needlesteer::sim
