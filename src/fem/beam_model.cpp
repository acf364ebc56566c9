#include "fem/beam_model.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace needlesteer::fem {
namespace {

BeamSection circular_tube(double ro, double ri, double nu) {
  BeamSection s;
  s.area = std::numbers::pi * (ro * ro - ri * ri);
  s.inertia = 0.25 * std::numbers::pi * (std::pow(ro, 4) - std::pow(ri, 4));
  s.polar_inertia = 2.0 * s.inertia;
  // Cowper (1966) shear coefficient of a hollow circle; m = 0 gives 6(1+nu)/(7+6nu).
  const double m = ri / ro, m2 = (1.0 + m * m) * (1.0 + m * m);
  const double k = 6.0 * (1.0 + nu) * m2 / ((7.0 + 6.0 * nu) * m2 + (20.0 + 12.0 * nu) * m * m);
  s.shear_area = k * s.area;
  return s;
}

// Bending block on (w_a, phi_a, w_b, phi_b); `sign` = +1 for (u_y, theta_z), -1 for (u_z, theta_y).
template <class Block>
void bending_stiffness_block(Block&& k, double EI, double l, double phi, double sign) {
  const double c = EI / ((1.0 + phi) * l * l * l);
  const double s = sign;
  const double a = 12 * c, b = 6 * l * c * s, d = (4 + phi) * l * l * c, e = (2 - phi) * l * l * c;
  k << a, b, -a, b,   //
      b, d, -b, e,    //
      -a, -b, a, -b,  //
      b, e, -b, d;
}

template <class Block>
void bending_mass_block(Block&& m, double rhoA, double rhoI, double l, double sign) {
  const double t = rhoA * l / 420.0, s = sign;
  Eigen::Matrix4d mt;
  mt << 156, 22 * l * s, 54, -13 * l * s,             //
      22 * l * s, 4 * l * l, 13 * l * s, -3 * l * l,  //
      54, 13 * l * s, 156, -22 * l * s,               //
      -13 * l * s, -3 * l * l, -22 * l * s, 4 * l * l;
  Eigen::Matrix4d mr;                            // rotary inertia of the cross-sections
  mr << 36, 3 * l * s, -36, 3 * l * s,           //
      3 * l * s, 4 * l * l, -3 * l * s, -l * l,  //
      -36, -3 * l * s, 36, -3 * l * s,           //
      3 * l * s, -l * l, -3 * l * s, 4 * l * l;
  m = t * mt + (rhoI / (30.0 * l)) * mr;
}

// Scatters a 4x4 block on local indices idx into the 12x12 matrix.
void scatter4(Mat12& K, const Eigen::Matrix4d& b, const int (&idx)[4]) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) K(idx[i], idx[j]) += b(i, j);
}

}  // namespace

BeamModel::BeamModel(const NeedleConfig& c) {
  if (c.nodes < 2) throw InputError("needle.nodes", "a beam needs at least 2 nodes, got " + std::to_string(c.nodes));
  if (!(c.length > 0)) throw InputError("needle.length", "must be positive");
  if (!(c.outer_radius > 0)) throw InputError("needle.outer_radius", "must be positive");
  if (!(c.inner_radius >= 0 && c.inner_radius < c.outer_radius))
    throw InputError("needle.inner_radius", "must be in [0, outer_radius)");
  if (!(c.young_modulus > 0)) throw InputError("needle.young_modulus", "must be positive");
  if (!(c.poisson_ratio > -1 && c.poisson_ratio < 0.5))
    throw InputError("needle.poisson_ratio", "must be in (-1, 0.5)");
  if (!(c.density > 0)) throw InputError("needle.density", "must be positive");
  if (!(c.rayleigh_mass >= 0) || !(c.rayleigh_stiffness >= 0))
    throw InputError("needle.rayleigh_*", "Rayleigh coefficients must be non-negative");
  if (c.beam == "euler-bernoulli") theory_ = BeamTheory::kEulerBernoulli;
  else if (c.beam == "timoshenko") theory_ = BeamTheory::kTimoshenko;
  else throw InputError("needle.beam", "unknown beam theory '" + c.beam + "' (euler-bernoulli | timoshenko)");
  if (c.mass == "lumped") mass_kind_ = BeamMassKind::kLumped;
  else if (c.mass == "consistent") mass_kind_ = BeamMassKind::kConsistent;
  else throw InputError("needle.mass", "unknown mass kind '" + c.mass + "' (lumped | consistent)");

  nodes_ = c.nodes;
  length_ = c.length;
  l0_ = c.length / (c.nodes - 1);
  E_ = c.young_modulus;
  G_ = c.young_modulus / (2.0 * (1.0 + c.poisson_ratio));
  rho_ = c.density;
  alpha_ = c.rayleigh_mass;
  beta_ = c.rayleigh_stiffness;
  section_ = circular_tube(c.outer_radius, c.inner_radius, c.poisson_ratio);

  const double l = l0_, A = section_.area, I = section_.inertia, J = section_.polar_inertia;
  const double phi = theory_ == BeamTheory::kTimoshenko ? 12.0 * E_ * I / (G_ * section_.shear_area * l * l) : 0.0;

  // Stiffness (Przemieniecki), DOFs [ux uy uz rx ry rz]_a [ux uy uz rx ry rz]_b.
  k_local_.setZero();
  const double ka = E_ * A / l, kt = G_ * J / l;
  k_local_(0, 0) = k_local_(6, 6) = ka;
  k_local_(0, 6) = k_local_(6, 0) = -ka;
  k_local_(3, 3) = k_local_(9, 9) = kt;
  k_local_(3, 9) = k_local_(9, 3) = -kt;
  Eigen::Matrix4d b;
  bending_stiffness_block(b, E_ * I, l, phi, +1.0);
  scatter4(k_local_, b, {1, 5, 7, 11});
  bending_stiffness_block(b, E_ * I, l, phi, -1.0);
  scatter4(k_local_, b, {2, 4, 8, 10});

  // Consistent mass: axial, torsional, bending with rotary inertia.
  m_local_.setZero();
  const double ma = rho_ * A * l / 6.0, mt = rho_ * J * l / 6.0;
  m_local_(0, 0) = m_local_(6, 6) = 2 * ma;
  m_local_(0, 6) = m_local_(6, 0) = ma;
  m_local_(3, 3) = m_local_(9, 9) = 2 * mt;
  m_local_(3, 9) = m_local_(9, 3) = mt;
  bending_mass_block(b, rho_ * A, rho_ * I, l, +1.0);
  scatter4(m_local_, b, {1, 5, 7, 11});
  bending_mass_block(b, rho_ * A, rho_ * I, l, -1.0);
  scatter4(m_local_, b, {2, 4, 8, 10});

  constexpr int def[7] = {6, 3, 4, 5, 9, 10, 11};  // u_b,x, theta_a, theta_b
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) k_def_(i, j) = k_local_(def[i], def[j]);
}

}  // namespace needlesteer::fem
