#include "fem/verification_beam.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "fem/beam_forces.hpp"
#include "fem/beam_interpolation.hpp"
#include "fem/beam_model.hpp"
#include "fem/beam_state.hpp"
#include "fem/beam_static.hpp"
#include "fem/elastica.hpp"

namespace needlesteer::fem {
namespace {

constexpr double kPi = std::numbers::pi;

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// A base pose off the world axes, so the cases also exercise the frame handling.
Pose tilted_base() { return {Vec3(0.01, -0.02, 0.03), so3_exp(Vec3(0.3, -0.5, 0.7))}; }

BeamState solve_tip_load(const BeamModel& model, const Pose& base, const Vec3& force, int load_steps) {
  BeamState s = make_rest_state(model, base);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dofs());
  load.segment<3>(model.dofs() - 6) = force;
  BeamStaticOptions opt;
  opt.load_steps = load_steps;
  const BeamStaticResult r = solve_static(model, s, load, opt);
  if (!r.converged) throw NumericalError("beam verification: static solve did not converge");
  return s;
}

// Total rotation about the base z axis accumulated node to node (each step well below pi).
double accumulated_rotation(const BeamState& s, const Vec3& axis) {
  double a = 0;
  for (size_t i = 0; i + 1 < s.R.size(); ++i) a += so3_log(s.R[i + 1] * s.R[i].transpose()).dot(axis);
  return a;
}

void cantilever(const BeamModel& m, VerificationTable& t) {
  const Pose base = tilted_base();
  const double EI = m.bending_stiffness(), L = m.length();
  const double P = 1e-4 * EI / (L * L);  // small: linear theory holds to ~1e-8
  const BeamState s = solve_tip_load(m, base, P * base.R.col(1), 1);
  const double w = (s.tip() - base.apply(Vec3(L, 0, 0))).dot(base.R.col(1));
  // Reached 1.1e-9 (the 1e-8 nonlinear part of the load); EI x 1.01 is off by 1e-2.
  t.push_back({"beam: cantilever tip deflection, PL^3/(3EI), PL^2/EI = 1e-4", P * L * L * L / (3 * EI), w, 1e-8});
}

void end_moment(const BeamModel& m, VerificationTable& t) {
  const Pose base = tilted_base();
  const double EI = m.bending_stiffness(), L = m.length();
  const Vec3 z = base.R.col(2);
  // Not a full turn (M = 2 pi EI / L): a closed loop puts the tip on the base for any radius.
  for (double frac : {0.25, 0.5, 0.75, 0.9}) {
    const double M = frac * 2 * kPi * EI / L;
    BeamState s = make_rest_state(m, base);
    Eigen::VectorXd load = Eigen::VectorXd::Zero(m.dofs());
    load.segment<3>(m.dofs() - 3) = M * z;
    BeamStaticOptions opt;
    opt.load_steps = static_cast<int>(std::ceil(frac * 16));
    if (!solve_static(m, s, load, opt).converged)
      throw NumericalError("beam verification: end moment did not converge");
    const std::string tag = " (M = " + fmt(frac) + " x 2 pi EI/L)";
    t.push_back({"beam: end moment, tip rotation ML/EI" + tag, M * L / EI, accumulated_rotation(s, z),
                 1e-12});  // reached 6e-16
    // The tip lies on the circle of radius EI/M through the base, centre on the base y axis.
    const double R = EI / M;
    const Vec3 centre = base.p + R * base.R.col(1);
    t.push_back({"beam: end moment, tip on the arc of radius EI/M" + tag, R, (s.tip() - centre).norm(), 0.01});
  }
}

void elastica_cases(const BeamModel& m, VerificationTable& t) {
  const Pose base = tilted_base();
  const double EI = m.bending_stiffness(), L = m.length();
  // Tolerances about 10x the discretization error reached (5.5e-5 .. 1.05e-3 deflection,
  // 2.2e-5 .. 1.6e-4 axial), so EI x 1.01 (deflection off by ~1e-2 at small loads) fails.
  const double tol_deflection[] = {5e-4, 2e-3, 5e-3, 1e-2, 1.5e-2}, tol_axial[] = {2.5e-4, 1e-3, 2e-3, 2e-3, 1e-3};
  int row = 0;
  for (double alpha : {0.5, 1.0, 2.0, 5.0, 10.0}) {
    const ElasticaTip ref = elastica_cantilever_tip(alpha);
    const BeamState s = solve_tip_load(m, base, alpha * EI / (L * L) * base.R.col(1), static_cast<int>(2 + 2 * alpha));
    const Vec3 tip = base.R.transpose() * (s.tip() - base.p) / L;
    const std::string tag = " (PL^2/EI = " + fmt(alpha) + ")";
    t.push_back(
        {"beam: large tip load vs elastica, deflection / L" + tag, ref.deflection, tip.y(), tol_deflection[row]});
    t.push_back({"beam: large tip load vs elastica, axial tip position / L" + tag, ref.axial, tip.x(), tol_axial[row]});
    ++row;
  }
}

void invariance(const BeamModel& m, VerificationTable& t) {
  const Pose base = tilted_base();
  const double EI = m.bending_stiffness(), L = m.length();
  BeamState s = solve_tip_load(m, base, 2.0 * EI / (L * L) * base.R.col(1), 4);
  Eigen::VectorXd f, g;
  beam_internal_force(m, s, f);
  const Pose moved{Vec3(0.2, 0.1, -0.3), so3_exp(Vec3(1.1, 2.0, -0.4))};
  place_base_rigidly(m, s, moved);
  beam_internal_force(m, s, g);
  const Mat3 Q = moved.R * base.R.transpose();
  double err = 0;
  for (int i = 0; i < m.nodes(); ++i)
    for (int k = 0; k < 2; ++k)
      err = std::max(err, (g.segment<3>(6 * i + 3 * k) - Q * f.segment<3>(6 * i + 3 * k)).norm());
  t.push_back({"beam: rigid motion of a deformed beam rotates f, max |f' - Q f| / max |f|", 0,
               err / f.lpNorm<Eigen::Infinity>(), 1e-8});
  BeamState r = make_rest_state(m, base);
  place_base_rigidly(m, r, moved);
  beam_internal_force(m, r, g);
  t.push_back({"beam: rigidly moved rest beam, max |f| / max |f| of the bent beam", 0,
               g.lpNorm<Eigen::Infinity>() / f.lpNorm<Eigen::Infinity>(), 1e-8});
}

// Central-difference derivative of any function of the state along DOF j.
template <class F>
auto fd_column(const BeamModel& m, const BeamState& s, int j, double h, F&& fn) {
  BeamState p = s, q = s;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(m.dofs());
  d(j) = h;
  apply_displacement(m, p, d);
  apply_displacement(m, q, -d);
  return ((fn(p) - fn(q)) / (2 * h)).eval();
}

// FD steps: `rel` times the element length for translations, `rel` rad for rotations.
double step_of(const BeamModel& m, int j, double rel = 1e-6) { return (j % 6) < 3 ? rel * m.element_length() : rel; }

void derivatives(const BeamModel& m, VerificationTable& t) {
  const Pose base = tilted_base();
  const double EI = m.bending_stiffness(), L = m.length();
  // f = -dE/dq at a large deformation (checks the co-rotational B matrix).
  const BeamState big =
      solve_tip_load(m, base, 5.0 * EI / (L * L) * base.R.col(1) + 1.0 * EI / (L * L) * base.R.col(2), 6);
  Eigen::VectorXd f;
  beam_internal_force(m, big, f);
  Eigen::VectorXd fd(m.dofs());
  for (int j = 0; j < m.dofs(); ++j)
    fd(j) = -fd_column(m, big, j, step_of(m, j),
                       [&](const BeamState& x) { return Eigen::Matrix<double, 1, 1>(beam_elastic_energy(m, x)); })(0);
  t.push_back(
      {"beam: internal force vs -dE/dq (finite differences), large deflection", 0, (f - fd).norm() / f.norm(), 1e-6});

  // Tangent stiffness vs -df/dq: material tangent at a small deformation, consistent at a large one.
  const BeamState small = solve_tip_load(m, base, 1e-3 * EI / (L * L) * base.R.col(1), 1);
  for (const auto& [state, kind, name, tol] :
       {std::tuple{&small, BeamTangent::kMaterial, "material tangent, small deflection", 1e-7},  // reached 8e-9
        std::tuple{&big, BeamTangent::kConsistent, "consistent tangent, large deflection", 1e-6}}) {
    Eigen::MatrixXd K, Kfd(m.dofs(), m.dofs());
    beam_stiffness(m, *state, kind, K);
    for (int j = 0; j < m.dofs(); ++j)
      // A different step from the element-wise differences of the consistent tangent.
      Kfd.col(j) = -fd_column(m, *state, j, step_of(m, j, 3e-6), [&](const BeamState& x) {
        Eigen::VectorXd g;
        beam_internal_force(m, x, g);
        return g;
      });
    t.push_back(
        {std::string("beam: ") + name + " vs -df/dq (finite differences)", 0, (K - Kfd).norm() / Kfd.norm(), tol});
  }

  // Interpolation Jacobian dp(s)/dq vs finite differences, inside elements and at a node.
  double err = 0, scale = 0;
  for (double s : {0.37 * L, 0.5 * L, 0.93 * L}) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, m.dofs()), Jfd(3, m.dofs());
    beam_point_jacobian(m, big, s).add_to_full(J);
    for (int j = 0; j < m.dofs(); ++j)
      Jfd.col(j) =
          fd_column(m, big, j, step_of(m, j), [&](const BeamState& x) { return beam_point(m, x, s).position; });
    err = std::max(err, (J - Jfd).norm());
    scale = std::max(scale, Jfd.norm());
  }
  t.push_back({"beam: interpolation Jacobian dp(s)/dq vs finite differences", 0, err / scale, 1e-6});
}

}  // namespace

VerificationTable verify_beam() {
  const BeamModel model{NeedleConfig{}};
  VerificationTable t;
  cantilever(model, t);
  end_moment(model, t);
  elastica_cases(model, t);
  invariance(model, t);
  derivatives(model, t);
  return t;
}

}  // namespace needlesteer::fem
