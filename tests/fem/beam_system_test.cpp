// The needle's implicit-Euler step pieces: base response G, static limit, prescribed base; its
// block-tridiagonal Cholesky against a dense factorization, and the needle's matrix block tridiagonal.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "fem/beam_forces.hpp"
#include "fem/beam_static.hpp"
#include "fem/beam_system.hpp"
#include "fem/block_tridiagonal.hpp"

namespace needlesteer::fem {
namespace {

NeedleConfig damped() {
  NeedleConfig c;
  c.rayleigh_mass = 1.0;
  c.rayleigh_stiffness = 1e-3;
  return c;
}

TEST(BeamSystem, BaseResponseMatchesAReassembly) {
  const BeamModel m{damped()};
  BeamState s = make_rest_state(m, Pose{});
  s.v.setRandom();
  s.v *= 1e-3;
  BeamSystem sys(m);
  const double h = 0.02;
  // Base end pose: translated only, so the rotation part of delta() is exactly linear.
  const Pose end{Vec3(0.001, -0.0005, 0.0002), Mat3::Identity()};
  sys.assemble(s, h, end);
  const Eigen::VectorXd dv0 = sys.free_dv();
  const Eigen::MatrixXd G = sys.base_response();
  ASSERT_GT(G.norm(), 1.0);
  for (int k = 0; k < 6; ++k) {
    Vec6 d = Vec6::Zero();
    d(k) = k < 3 ? 1e-4 : 1e-3;
    BeamSystem other(m);
    other.assemble(s, h, end.moved_by(d));
    EXPECT_LT((other.free_dv() - (dv0 + G * d)).norm(), 1e-9 * (G * d).norm()) << k;
  }
}

TEST(BeamSystem, SolveInvertsTheMatrix) {
  const BeamModel m{NeedleConfig{}};
  const BeamState s = make_rest_state(m, Pose{});
  BeamSystem sys(m);
  sys.assemble(s, 0.02, s.base);
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(m.free_dofs(), 3), Y = X;
  sys.solve_in_place(Y);
  EXPECT_LT((sys.matrix() * Y - X).norm(), 1e-9 * X.norm());
}

TEST(BeamSystem, DampedStepsSettleOnTheStaticSolution) {
  const BeamModel m{damped()};
  const double EI = m.bending_stiffness(), L = m.length();
  const Pose base{Vec3(0, 0, 0.1), so3_exp(Vec3(0, 0.4, 0))};
  Eigen::VectorXd load = Eigen::VectorXd::Zero(m.dofs());
  load.segment<3>(m.dofs() - 6) = (0.5 * EI / (L * L)) * base.R.col(2);
  BeamState ref = make_rest_state(m, base);
  ASSERT_TRUE(solve_static(m, ref, load).converged);

  BeamState s = make_rest_state(m, base);
  BeamSystem sys(m);
  const double h = 0.02;
  Eigen::VectorXd dv(m.free_dofs());
  for (int step = 0; step < 400; ++step) {
    sys.assemble(s, h, base);
    dv = h * load.tail(m.free_dofs());  // the tip force as an impulse over the step
    sys.solve_in_place(dv);
    dv += sys.free_dv();
    sys.apply(s, dv);
  }
  const double w = (ref.tip() - base.apply(Vec3(L, 0, 0))).norm();
  ASSERT_GT(w, 0.01);
  EXPECT_LT((s.tip() - ref.tip()).norm(), 1e-6 * w);
  EXPECT_LT(s.v.norm(), 1e-6);
  // At rest the clamp holds the tip load: reaction force = -load, moment = -(tip - base) x load.
  const Vec6 wrench = base_wrench(m, s);
  const Vec3 F = load.segment<3>(m.dofs() - 6);
  EXPECT_LT((wrench.head<3>() + F).norm(), 1e-5 * F.norm());
  EXPECT_LT((wrench.tail<3>() + (s.tip() - base.p).cross(F)).norm(), 1e-5 * F.norm() * L);
}

TEST(BeamSystem, PrescribedBaseMotionIsExact) {
  const BeamModel m{NeedleConfig{}};
  BeamState s = make_rest_state(m, Pose{});
  BeamSystem sys(m);
  const double h = 0.02;
  Pose end = s.base;
  for (int step = 0; step < 20; ++step) {
    end = end.moved_by((Vec6() << 2e-3 * h, 0, 0, 0, 0.05 * h, 0.1 * h).finished());
    sys.assemble(s, h, end);
    sys.apply(s, sys.free_dv());
  }
  EXPECT_LT((s.x[0] - end.p).norm(), 1e-15);
  EXPECT_LT((s.R[0] - end.R).norm(), 1e-15);
  EXPECT_LT((s.v.head<6>() - (Vec6() << 2e-3, 0, 0, 0, 0.05, 0.1).finished()).norm(), 1e-9);
  // The needle follows its slowly rotating base almost rigidly.
  EXPECT_LT((s.tip() - end.apply(Vec3(m.length(), 0, 0))).norm(), 1e-4 * m.length());
}

TEST(BeamSystem, NonFiniteStateIsANumericalError) {
  const BeamModel m{NeedleConfig{}};
  BeamState s = make_rest_state(m, Pose{});
  s.v(10) = std::numeric_limits<double>::quiet_NaN();
  BeamSystem sys(m);
  EXPECT_THROW(sys.assemble(s, 0.02, s.base), NumericalError);
}

/// A random SPD block-tridiagonal matrix of n 6 x 6 blocks: B B^T + I with B block lower
/// bidiagonal; its scales spread over `spread` decades from block to block (as the needle's
/// translation and rotation DOFs do).
Eigen::MatrixXd random_band(int n, double spread) {
  std::srand(11);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int i = 0; i < n; ++i) {
    B.block<6, 6>(6 * i, 6 * i) = Eigen::MatrixXd::Random(6, 6);
    if (i > 0) B.block<6, 6>(6 * i, 6 * (i - 1)) = Eigen::MatrixXd::Random(6, 6);
  }
  Eigen::VectorXd scale(6 * n);
  for (int k = 0; k < 6 * n; ++k) scale[k] = std::pow(10.0, spread * (k % 6) / 5.0);
  const Eigen::MatrixXd a = B * B.transpose() + Eigen::MatrixXd::Identity(6 * n, 6 * n);
  return scale.asDiagonal() * a * scale.asDiagonal();
}

TEST(BlockTridiagonalCholesky, SolvesLikeADenseFactorization) {
  for (const double spread : {0.0, 6.0}) {
    const Eigen::MatrixXd a = random_band(12, spread);
    BlockTridiagonalCholesky f;
    ASSERT_TRUE(f.compute(a));
    const Eigen::MatrixXd x = Eigen::MatrixXd::Random(72, 4);
    Eigen::MatrixXd y = x;
    f.solve_in_place(y);
    const Eigen::MatrixXd dense = a.ldlt().solve(x);
    EXPECT_LT((y - dense).norm(), 1e-10 * dense.norm()) << spread;
    EXPECT_LT((a * y - x).norm(), 1e-10 * x.norm()) << spread;
    Eigen::VectorXd v = x.col(1);
    f.solve_in_place(v);
    EXPECT_EQ(v, y.col(1));
  }
}

TEST(BlockTridiagonalCholesky, RefusesAnIndefiniteMatrix) {
  Eigen::MatrixXd a = random_band(4, 0.0);
  a.block<6, 6>(12, 12) -= 100.0 * Eigen::MatrixXd::Identity(6, 6);  // the third pivot goes negative
  BlockTridiagonalCholesky f;
  EXPECT_FALSE(f.compute(a));
}

TEST(BlockTridiagonalCholesky, TheNeedleMatrixIsBlockTridiagonal) {
  NeedleConfig c;
  c.rayleigh_mass = 1.0;
  c.rayleigh_stiffness = 1e-3;
  const BeamModel m{c};
  BeamState s = make_rest_state(m, Pose{});
  for (int i = 1; i < m.nodes(); ++i) {  // a bent, twisted needle
    s.x[i] += Vec3(0.0, 1e-3 * i * i, -5e-4 * i);
    s.R[i] = so3_exp(Vec3(0.02 * i, -0.03 * i, 0.01 * i)) * s.R[i];
  }
  update_frames(m, s);
  BeamSystem sys(m);
  sys.assemble(s, 0.02, s.base);
  const Eigen::MatrixXd& a = sys.matrix();
  ASSERT_EQ(a.rows(), 72);
  double outside = 0.0;
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j)
      if (std::abs(i / 6 - j / 6) > 1) outside = std::max(outside, std::abs(a(i, j)));
  EXPECT_EQ(outside, 0.0);
  ASSERT_GT((a.block<6, 6>(6, 0).norm()), 0.0);  // guard: neighbours are coupled
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(72, 3), y = x;
  sys.solve_in_place(y);
  EXPECT_LT((a * y - x).norm(), 1e-9 * x.norm());
}

}  // namespace
}  // namespace needlesteer::fem
