#pragma once
#include "core/layers.hpp"
// One linear tetrahedron, co-rotational linear elasticity.
//
// Rotation choice: the polar decomposition F = R S of the deformation gradient
// F = Ds Dm^-1 (Ds, Dm: edge matrices [x1-x0, x2-x0, x3-x0] deformed / rest), computed by
// Higham's scaled Newton iteration to machine precision. Unlike SOFA's "large" QR frame it does
// not depend on the node order, so a homogeneous deformation gives the same rotation in every
// element: the constant-strain patch test is exact, and rigid motions are reproduced exactly.
//
// Element force (12, N) for node positions x_e (12, m):  f_e = -R K0 (R^T x_e - X_e),
// with K0 = V B^T C B the 12x12 small-strain rest stiffness (N/m). Tangent used everywhere:
// K_e = R K0 R^T (the usual co-rotational approximation, symmetric positive semi-definite;
// it neglects dR/dx).
//
// The hot loops (tissue_forces.cpp) never multiply by K0: for a displacement gradient
// H = sum_b u_b g_b^T, (K0 u)_a = V sigma(H) g_a with sigma = lambda tr(H) I + mu (H + H^T), and
// R K0_ab R^T = V (lambda r_a r_b^T + mu r_b r_a^T + mu (g_a . g_b) I) with r = R g. The same
// numbers up to round-off; the 960-tet MM phase fell from 0.274 to 0.224 ms
// (docs/results/2026-12-25-stress-form-step.md).
#include <Eigen/Core>
#include <array>

#include "core/pose.hpp"
#include "fem/material.hpp"

namespace needlesteer::fem {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

struct TetRest {
  Mat3 Dm_inv;                // inverse rest edge matrix (1/m)
  std::array<Vec3, 4> grad;   // shape function gradients dN_i/dX (1/m), sum zero
  double volume = 0;          // m^3
  double lambda = 0, mu = 0;  // Lame parameters (Pa)
  Mat12 K0;                   // rest stiffness (N/m), node-major dofs
};

/// Lame parameters (Pa) of E (Pa), nu.
double lame_lambda(double E, double nu);
double lame_mu(double E, double nu);

/// Rest data of the tet X[0..3] (m). Throws NumericalError when its volume is not positive.
TetRest make_tet_rest(const std::array<Vec3, 4>& X, double young_modulus, double poisson_ratio);

/// Deformation gradient of the element for deformed node positions x[0..3] (m).
Mat3 deformation_gradient(const TetRest& rest, const std::array<Vec3, 4>& x);

/// Rotation of the polar decomposition of F (det F > 0 required; NumericalError otherwise).
Mat3 polar_rotation(const Mat3& F);

}  // namespace needlesteer::fem
