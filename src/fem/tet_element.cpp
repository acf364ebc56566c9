#include "fem/tet_element.hpp"
#include "core/layers.hpp"

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace needlesteer::fem {

double lame_lambda(double E, double nu) { return E * nu / ((1 + nu) * (1 - 2 * nu)); }
double lame_mu(double E, double nu) { return E / (2 * (1 + nu)); }

TetRest make_tet_rest(const std::array<Vec3, 4>& X, double young_modulus, double poisson_ratio) {
  TetRest r;
  Mat3 Dm;
  Dm << X[1] - X[0], X[2] - X[0], X[3] - X[0];
  r.volume = Dm.determinant() / 6.0;
  if (!(r.volume > 0)) throw NumericalError("tetrahedron with non-positive rest volume " + std::to_string(r.volume));
  r.Dm_inv = Dm.inverse();
  // dN_i/dX for i = 1..3 are the rows of Dm^-1; dN_0 = -(sum of the others).
  for (int i = 0; i < 3; ++i) r.grad[i + 1] = r.Dm_inv.row(i).transpose();
  r.grad[0] = -(r.grad[1] + r.grad[2] + r.grad[3]);
  // K0_ab = V (lambda g_a g_b^T + mu g_b g_a^T + mu (g_a . g_b) I): small-strain isotropic stiffness.
  const double lambda = lame_lambda(young_modulus, poisson_ratio), mu = lame_mu(young_modulus, poisson_ratio);
  r.lambda = lambda;
  r.mu = mu;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      r.K0.block<3, 3>(3 * a, 3 * b) =
          r.volume * (lambda * r.grad[a] * r.grad[b].transpose() + mu * r.grad[b] * r.grad[a].transpose() +
                      mu * r.grad[a].dot(r.grad[b]) * Mat3::Identity());
  return r;
}

Mat3 deformation_gradient(const TetRest& rest, const std::array<Vec3, 4>& x) {
  Mat3 Ds;
  Ds << x[1] - x[0], x[2] - x[0], x[3] - x[0];
  return Ds * rest.Dm_inv;
}

Mat3 polar_rotation(const Mat3& F) {
  const double det = F.determinant();
  if (!(det > 0)) throw NumericalError("inverted or degenerate element (det F = " + std::to_string(det) + ")");
  // Higham's Newton iteration X <- (g X + X^-T / g) / 2, scaled while far from converged;
  // quadratic convergence: once an update falls below 1e-4, X is within about 1e-8 of R, and
  // one extra unscaled step brings it to machine precision.
  Mat3 X = F;
  for (int it = 0; it < 40; ++it) {
    const Mat3 Xinv = X.inverse();
    const double diff_scale = X.norm();
    double g = 1.0;
    if (it < 6) {
      g = std::sqrt(Xinv.norm() / diff_scale);
      if (std::abs(g - 1.0) < 1e-3) g = 1.0;
    }
    const Mat3 Xn = 0.5 * (g * X + Xinv.transpose() / g);
    const double d = (Xn - X).norm();
    X = Xn;
    if (d < 1e-4) {
      X = 0.5 * (X + X.inverse().transpose());
      return X;
    }
  }
  throw NumericalError("polar decomposition did not converge");
}

}  // namespace needlesteer::fem
