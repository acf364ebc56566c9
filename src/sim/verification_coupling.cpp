#include "sim/verification_coupling.hpp"
#include "core/layers.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/rng.hpp"
#include "sim/gauss_seidel.hpp"

namespace needlesteer::sim {
namespace {

Eigen::MatrixXd random_matrix(Rng& rng, int r, int c) {
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = rng.uniform(-1.0, 1.0);
  return m;
}

/// A two-body system of eq. 1: SPD A_i (N/m), constraint Jacobians H_i, loads b_i (N).
struct TwoBodies {
  Eigen::MatrixXd A1, A2, H1, H2;
  Eigen::VectorXd b1, b2, delta;
};

TwoBodies make_two_bodies(std::uint64_t seed, int n1, int n2, int m) {
  Rng rng(seed);
  TwoBodies s;
  const Eigen::MatrixXd R1 = random_matrix(rng, n1, n1), R2 = random_matrix(rng, n2, n2);
  s.A1 = 1e3 * (R1 * R1.transpose() + n1 * Eigen::MatrixXd::Identity(n1, n1));
  s.A2 = 1e4 * (R2 * R2.transpose() + n2 * Eigen::MatrixXd::Identity(n2, n2));
  s.H1 = random_matrix(rng, m, n1);
  s.H2 = random_matrix(rng, m, n2);
  s.b1 = random_matrix(rng, n1, 1);
  s.b2 = random_matrix(rng, n2, 1);
  s.delta = 1e-4 * random_matrix(rng, m, 1);
  return s;
}

/// The constraint-space problem of eq. 2-3 (A_i x_i = b_i + H_i^T lambda, gap g = H x - delta).
ConstraintProblem condense(const TwoBodies& s, Eigen::VectorXd& x1_free, Eigen::VectorXd& x2_free, Eigen::MatrixXd& C1,
                           Eigen::MatrixXd& C2) {
  const Eigen::LDLT<Eigen::MatrixXd> f1(s.A1), f2(s.A2);
  x1_free = f1.solve(s.b1);
  x2_free = f2.solve(s.b2);
  C1 = f1.solve(s.H1.transpose());  // A1^-1 H1^T
  C2 = f2.solve(s.H2.transpose());
  ConstraintProblem p;
  p.W = s.H1 * C1 + s.H2 * C2;
  p.g_free = s.H1 * x1_free + s.H2 * x2_free - s.delta;
  return p;
}

double symmetry_error(const Eigen::MatrixXd& W) { return (W - W.transpose()).norm() / W.norm(); }

double min_eigen_ratio(const Eigen::MatrixXd& W) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (W + W.transpose()));
  return es.eigenvalues().minCoeff() / es.eigenvalues().cwiseAbs().maxCoeff();
}

GaussSeidelSettings tight() {
  GaussSeidelSettings s;
  s.max_iterations = 20000;
  s.tolerance = 1e-14;
  return s;
}

}  // namespace

VerificationTable verify_coupling() {
  VerificationTable table;

  // 1. Bilateral-only: PGS equals the dense KKT solve of eq. 1.
  {
    const int n1 = 15, n2 = 12, m = 6;
    const TwoBodies s = make_two_bodies(7, n1, n2, m);
    Eigen::VectorXd x1f, x2f;
    Eigen::MatrixXd C1, C2;
    ConstraintProblem p = condense(s, x1f, x2f, C1, C2);
    p.blocks = {{BlockKind::kBilateral, 0, 3}, {BlockKind::kBilateral, 3, 3}};
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
    GaussSeidelSolver pgs;
    pgs.solve(p, lambda, tight());
    Eigen::VectorXd x(n1 + n2);
    x << x1f + C1 * lambda, x2f + C2 * lambda;

    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n1 + n2 + m, n1 + n2 + m);
    K.block(0, 0, n1, n1) = s.A1;
    K.block(n1, n1, n2, n2) = s.A2;
    K.block(0, n1 + n2, n1, m) = -s.H1.transpose();
    K.block(n1, n1 + n2, n2, m) = -s.H2.transpose();
    K.block(n1 + n2, 0, m, n1) = s.H1;
    K.block(n1 + n2, n1, m, n2) = s.H2;
    Eigen::VectorXd rhs(n1 + n2 + m);
    rhs << s.b1, s.b2, s.delta;
    const Eigen::VectorXd kkt = K.fullPivLu().solve(rhs);
    const double dx = (x - kkt.head(n1 + n2)).norm() / kkt.head(n1 + n2).norm();
    const double dl = (lambda - kkt.tail(m)).norm() / kkt.tail(m).norm();
    table.push_back({"coupling: PGS vs dense KKT (eq. 1), bilateral, |dx|/|x|", 0.0, dx, 1e-6});
    table.push_back({"coupling: PGS vs dense KKT (eq. 1), bilateral, |dlambda|/|lambda|", 0.0, dl, 1e-6});
    table.push_back({"coupling: W symmetric, |W - W^T|/|W|", 0.0, symmetry_error(p.W), 1e-12});
    table.push_back({"coupling: W positive semi-definite, min(eig)/max|eig| >= 0", 0.0,
                     std::min(0.0, min_eigen_ratio(p.W)), 1e-12});
  }

  // 2. Friction: random coupled shaft blocks; bounds and the stick/slip law hold.
  {
    const int n1 = 18, n2 = 12, m = 12;
    const TwoBodies s = make_two_bodies(11, n1, n2, m);
    Eigen::VectorXd x1f, x2f;
    Eigen::MatrixXd C1, C2;
    ConstraintProblem p = condense(s, x1f, x2f, C1, C2);
    for (int b = 0; b < 4; ++b) p.blocks.push_back({BlockKind::kLateralFriction, 3 * b, 3, b == 0 ? 0.05 : 0.0, 0.3});
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
    GaussSeidelSolver pgs;
    pgs.solve(p, lambda, tight());
    const Eigen::VectorXd g = p.g_free + p.W * lambda;
    double excess = 0.0, law = 0.0, lateral_gap = 0.0;
    for (const auto& blk : p.blocks) {
      const int r = blk.first_row;
      const double bound = blk.bound_constant + blk.friction_coefficient * lambda.segment<2>(r).norm();
      const double a = lambda[r + 2];
      excess = std::max(excess, std::abs(a) - bound);
      lateral_gap = std::max(lateral_gap, g.segment<2>(r).cwiseAbs().maxCoeff());
      // Stick: zero axial gap. Slide: force on the bound, opposing the axial slip.
      if (std::abs(a) < bound * (1 - 1e-9)) law = std::max(law, std::abs(g[r + 2]));
      else law = std::max(law, std::max(0.0, a * g[r + 2]));
    }
    table.push_back(
        {"coupling: friction bound |l_a| <= c + mu |l_lat|, max excess (N)", 0.0, std::max(0.0, excess), 1e-12});
    table.push_back({"coupling: friction stick/slip law, max violation (m or N m)", 0.0, law, 1e-9});
    table.push_back({"coupling: friction blocks, lateral gaps closed (m)", 0.0, lateral_gap, 1e-9});
    // The sweeps alone (no active-set direct stage) reach the same forces.
    GaussSeidelSettings sweeps = tight();
    sweeps.direct_start = false;
    Eigen::VectorXd plain = Eigen::VectorXd::Zero(m);
    pgs.solve(p, plain, sweeps);
    table.push_back({"coupling: friction, direct stage vs sweeps only, |dlambda|/|lambda|", 0.0,
                     (plain - lambda).norm() / lambda.norm(), 1e-8});
  }

  // 3. Analytic slip of one decoupled block: W = w I, lateral force -g_lat/w, axial on mu |l_lat|.
  {
    ConstraintProblem p;
    const double w = 1e-3;  // m/N
    p.W = w * Eigen::MatrixXd::Identity(3, 3);
    p.g_free = Eigen::Vector3d(1e-3, 0.0, 1e-3);
    p.blocks = {{BlockKind::kLateralFriction, 0, 3, 0.0, 0.3}};
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(3);
    GaussSeidelSolver pgs;
    pgs.solve(p, lambda, tight());
    table.push_back({"coupling: analytic slip, axial force -mu |g_lat|/w (N)", -0.3, lambda[2], 1e-12});
  }

  // 4. Analytic contact of two coupled rows: row 0 pressed (lambda = -g0/W00), row 1 separating.
  {
    ConstraintProblem p;
    p.W.resize(2, 2);
    p.W << 2e-3, 1e-3, 1e-3, 2e-3;
    p.g_free = Eigen::Vector2d(-1e-3, 2e-3);
    p.blocks = {{BlockKind::kContact, 0, 1}, {BlockKind::kContact, 1, 1}};
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(2);
    GaussSeidelSolver pgs;
    pgs.solve(p, lambda, tight());
    table.push_back({"coupling: analytic contact, pressed row force (N)", 0.5, lambda[0], 1e-12});
    table.push_back({"coupling: analytic contact, separating row force (N)", 0.0, lambda[1], 1e-12});
  }
  return table;
}

}  // namespace needlesteer::sim
