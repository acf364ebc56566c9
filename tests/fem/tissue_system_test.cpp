#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <vector>

#include "core/error.hpp"
#include "fem/tissue_forces.hpp"
#include "fem/tissue_system.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::fem {
namespace {

std::shared_ptr<const TissueModel> gel() {
  const TetMesh mesh = make_box_mesh(MeshConfig{});
  return std::make_shared<const TissueModel>(mesh, TissueMaterial{}, mesh.nodes_with_tag("x+"));
}

TissueSolverOptions exact() {
  TissueSolverOptions o;
  o.refactor_every = 1;
  return o;
}

// Runs `steps` steps with gravity; returns the final state.
TissueState run(TissueSystem& sys, int steps, const Vec3& g) {
  TissueState s = TissueState::at_rest(sys.model());
  for (int k = 0; k < steps; ++k) {
    sys.assemble(s, g);
    const Eigen::VectorXd dv = sys.solve_free_motion();
    sys.integrate(s, dv);
  }
  return s;
}

TEST(TissueSystem, ImplicitEulerEquationHolds) {
  // A dv = b with b = h (f - (alpha M + (h + beta) K) v) on the free DOFs, checked with the
  // independently assembled K and M.
  auto m = gel();
  TissueSystem sys(m, exact(), 0.02);
  TissueState s = run(sys, 3, Vec3(0, -9.81, 0));
  ASSERT_GT(s.v.norm(), 0);
  sys.assemble(s, Vec3(0, -9.81, 0));
  const Eigen::VectorXd dv = sys.solve_free_motion();
  SparseMatrix K = m->full_pattern().make_matrix();
  assemble_stiffness(*m, s.rotations, K);
  Eigen::VectorXd f;
  internal_force(*m, s.x, s.rotations, f);
  f += gravity_force(*m, Vec3(0, -9.81, 0));
  Eigen::VectorXd Mdv(m->num_dofs()), Mv(m->num_dofs());
  for (int i = 0; i < m->num_nodes(); ++i) {
    Mdv.segment<3>(3 * i) = m->lumped_mass()[i] * dv.segment<3>(3 * i);
    Mv.segment<3>(3 * i) = m->lumped_mass()[i] * s.v.segment<3>(3 * i);
  }
  const double h = 0.02, a = m->material().rayleigh_mass, b = m->material().rayleigh_stiffness;
  const Eigen::VectorXd lhs = (1 + h * a) * Mdv + h * (h + b) * (K * dv);
  const Eigen::VectorXd rhs = h * (f - a * Mv - (h + b) * (K * s.v));
  Eigen::VectorXd lf(m->num_free_dofs()), rf(m->num_free_dofs());
  m->gather_free(lhs, lf);
  m->gather_free(rhs, rf);
  ASSERT_GT(rf.norm(), 0);
  EXPECT_LT((lf - rf).norm(), 1e-9 * rf.norm());
}

TEST(TissueSystem, ReuseWithPcgMatchesExactPath) {
  auto m = gel();
  TissueSystem exact_sys(m, exact(), 0.02);
  TissueSolverOptions reuse;
  reuse.refactor_every = 1000;
  reuse.refactor_rotation_threshold = 10.0;  // never by rotation
  reuse.pcg_tolerance = 1e-12;
  TissueSystem reuse_sys(m, reuse, 0.02);
  const Vec3 g(0, -9.81, 0);
  const TissueState a = run(exact_sys, 20, g), b = run(reuse_sys, 20, g);
  EXPECT_EQ(exact_sys.factorization_count(), 20);
  EXPECT_EQ(reuse_sys.factorization_count(), 1);
  EXPECT_GT(reuse_sys.stats().pcg_iterations, 0);
  const Eigen::VectorXd ua = a.x - m->rest_positions();
  ASSERT_GT(ua.norm(), 1e-5);
  EXPECT_LT((a.x - b.x).norm(), 1e-8 * ua.norm());
}

// free_motion "factorized": one solve with the factorization in use, no PCG. A frozen tangent
// changes the transient a little (bounded here) and not the equilibrium: the forces are exact.
TEST(TissueSystem, FactorizedFreeMotionKeepsTheEquilibriumAndBoundsTheTransient) {
  auto m = gel();
  TissueSystem exact_sys(m, exact(), 0.02);
  TissueSolverOptions frozen;
  frozen.free_motion = FreeMotionSolve::kFactorized;
  frozen.refactor_every = 1000;  // refactorized only when an element rotated 0.05 rad (the default)
  TissueSystem frozen_sys(m, frozen, 0.02);
  const Vec3 g(0, -9.81, 0);
  const TissueState a = run(exact_sys, 20, g), b = run(frozen_sys, 20, g);
  EXPECT_EQ(frozen_sys.stats().pcg_iterations, 0);
  const Eigen::VectorXd ua = a.x - m->rest_positions();
  ASSERT_GT(ua.norm(), 1e-5);
  const double transient = (a.x - b.x).norm() / ua.norm();
  EXPECT_GT(transient, 0.0);   // another scheme (the rotations do change)...
  EXPECT_LT(transient, 4e-3);  // ...that stays close: 4e-4 after 20 steps (the element rotations refactorize it)
  // Both settle on the same static equilibrium (400 steps = 8 s; the PCG path as the reference).
  TissueSolverOptions pcg = frozen;
  pcg.free_motion = FreeMotionSolve::kPcg;
  pcg.pcg_tolerance = 1e-12;
  TissueSystem pcg_sys(m, pcg, 0.02);
  const TissueState ea = run(pcg_sys, 400, g), eb = run(frozen_sys, 400, g);
  const Eigen::VectorXd ue = ea.x - m->rest_positions();
  EXPECT_LT((ea.x - eb.x).norm(), 1e-9 * ue.norm());  // 9e-16 reached
  EXPECT_LT(eb.v.norm(), 1e-9);                       // m/s: at rest (2e-15)
}

TEST(TissueSystem, RefactorsOnRotationThresholdAndCount) {
  auto m = gel();
  TissueSolverOptions o;
  o.refactor_every = 5;
  TissueSystem sys(m, o, 0.02);
  run(sys, 11, Vec3::Zero());
  EXPECT_EQ(sys.factorization_count(), 3);  // steps 1, 6, 11
  // The whole gel rotated by 0.2 rad through its fixed face: rotation threshold 0.05 triggers.
  TissueSolverOptions o2;
  o2.refactor_every = 1000;
  TissueSystem sys2(m, o2, 0.02);
  TissueState s = TissueState::at_rest(*m);
  sys2.assemble(s, Vec3::Zero());
  for (int i = 0; i < m->num_nodes(); ++i)
    s.x.segment<3>(3 * i) = so3_exp(Vec3(0, 0, 0.2)) * m->rest_positions().segment<3>(3 * i);
  sys2.assemble(s, Vec3::Zero());
  EXPECT_EQ(sys2.factorization_count(), 2);
  EXPECT_NEAR(sys2.stats().max_rotation_change, 0.0, 1e-12);  // measured against the new factorization
}

// The gel sagging under gravity: the states the background tests feed every system alike (a
// system's results are then a function of its factor alone).
std::vector<TissueState> sagging_states(const std::shared_ptr<const TissueModel>& m, int steps) {
  TissueSystem sys(m, exact(), 0.02);
  std::vector<TissueState> states{TissueState::at_rest(*m)};
  for (int k = 0; k + 1 < steps; ++k) {
    TissueState s = states.back();
    sys.assemble(s, Vec3(0, -9.81, 0));
    sys.integrate(s, sys.solve_free_motion());
    states.push_back(std::move(s));
  }
  return states;
}

// A background refactorization due at step k is switched in at step k + lag exactly: from there
// the free motion is bit-identical to that of a system that factorized A_k in step k, and in
// between it is the older factor's.
TEST(TissueSystem, BackgroundRefactorizationSwitchesInAtItsFixedStep) {
  auto m = gel();
  const std::vector<TissueState> states = sagging_states(m, 16);
  TissueSolverOptions now;
  now.free_motion = FreeMotionSolve::kFactorized;  // the factor's own solve: A0^-1 b
  now.refactor_every = 5;
  now.refactor_rotation_threshold = 10.0;  // by the count only
  TissueSolverOptions later = now;
  later.refactor_lag = 3;
  TissueSystem a(m, now, 0.02), b(m, later, 0.02);
  std::vector<int> switched, started;
  for (int k = 0; k < 16; ++k) {
    TissueState sa = states[k], sb = states[k];
    a.assemble(sa, Vec3(0, -9.81, 0));
    b.assemble(sb, Vec3(0, -9.81, 0));
    const Eigen::VectorXd da = a.solve_free_motion(), db = b.solve_free_motion();
    if (b.stats().refactorized) switched.push_back(k);
    if (b.stats().refactor_started) started.push_back(k);
    // Steps 0-4 share A_0's factor, 8-9 A_5's, 13-14 A_10's; 5-7, 10-12 and 15 wait for theirs.
    const bool same_factor = k < 5 || (k >= 8 && k < 10) || (k >= 13 && k < 15);
    EXPECT_EQ(da == db, same_factor) << k;
  }
  EXPECT_EQ(switched, (std::vector<int>{0, 8, 13}));  // the first one in its step
  EXPECT_EQ(started, (std::vector<int>{5, 10, 15}));
  EXPECT_EQ(b.factorization_count(), 3);
  EXPECT_EQ(a.factorization_count(), 4);  // 0, 5, 10, 15
}

// With the PCG free motion the staler preconditioner changes the iterations, not the solution.
TEST(TissueSystem, BackgroundRefactorizationKeepsThePcgSolution) {
  auto m = gel();
  TissueSolverOptions o;
  o.refactor_every = 4;
  o.refactor_lag = 2;
  o.pcg_tolerance = 1e-12;
  TissueSystem exact_sys(m, exact(), 0.02), bg(m, o, 0.02);
  const Vec3 g(0, -9.81, 0);
  const TissueState a = run(exact_sys, 20, g), b = run(bg, 20, g);
  EXPECT_GE(bg.factorization_count(), 5);
  const Eigen::VectorXd ua = a.x - m->rest_positions();
  ASSERT_GT(ua.norm(), 1e-5);
  EXPECT_LT((a.x - b.x).norm(), 1e-8 * ua.norm());
  TissueSystem again(m, o, 0.02);
  EXPECT_EQ(run(again, 20, g).x, b.x);  // run to run: bit-identical
}

TEST(TissueSystem, FixedNodesFollowPrescribedMotion) {
  auto m = gel();
  TissueSystem sys(m, exact(), 0.02);
  TissueState s = TissueState::at_rest(*m);
  const Pose motion{Vec3(0, 0.002, 0), so3_exp(Vec3(0, 0, 0.01))};
  for (int k = 0; k < 200; ++k) {
    s.set_fixed_motion(*m, motion);
    sys.assemble(s, Vec3::Zero());
    sys.integrate(s, sys.solve_free_motion());
  }
  for (int i : m->fixed_nodes())
    EXPECT_LT((s.x.segment<3>(3 * i) - motion.apply(m->rest_positions().segment<3>(3 * i))).norm(), 1e-15);
  // After 4 s with damping the whole gel has followed the rigid motion (no elastic load).
  double worst = 0;
  for (int i = 0; i < m->num_nodes(); ++i)
    worst = std::max(worst, (s.x.segment<3>(3 * i) - motion.apply(m->rest_positions().segment<3>(3 * i))).norm());
  EXPECT_LT(worst, 1e-4 * 0.002);
}

TEST(TissueSystem, ApplyInverseIsSymmetricAndConsistent) {
  auto m = gel();
  TissueSystem sys(m, exact(), 0.02);
  TissueState s = TissueState::at_rest(*m);
  sys.assemble(s, Vec3::Zero());
  TetLocation p{100, Eigen::Vector4d(0.1, 0.2, 0.3, 0.4)}, q{700, Eigen::Vector4d(0.25, 0.25, 0.25, 0.25)};
  const auto Cp = sys.point_compliance(p), Cq = sys.point_compliance(q);
  auto interp = [&](const TetLocation& at, const Eigen::Matrix<double, Eigen::Dynamic, 3>& C) {
    Mat3 W = Mat3::Zero();
    for (int a = 0; a < 4; ++a) W += at.bary[a] * C.middleRows<3>(3 * m->mesh().tets[at.tet][a]);
    return W;
  };
  const Mat3 Wpp = interp(p, Cp), Wpq = interp(p, Cq), Wqp = interp(q, Cp);
  EXPECT_GT(Wpp.trace(), 0);
  EXPECT_GT(Wpq.norm(), 0);
  EXPECT_LT((Wpq - Wqp.transpose()).norm(), 1e-10 * Wpq.norm());
  for (int i : m->fixed_nodes()) EXPECT_EQ(Cp.row(3 * i).norm(), 0.0);
  // A^-1 applied to A's own column gives the unit vector.
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(m->num_dofs(), 1), out(m->num_dofs(), 1);
  const int node = m->free_nodes()[10];
  Eigen::VectorXd unit_free = Eigen::VectorXd::Zero(m->num_free_dofs());
  unit_free[30] = 1.0;
  const Eigen::VectorXd col = sys.system_matrix() * unit_free;
  Eigen::VectorXd col_full = Eigen::VectorXd::Zero(m->num_dofs());
  m->scatter_free(col, col_full);
  e.col(0) = col_full;
  sys.apply_inverse(e, out);
  EXPECT_NEAR(out(3 * node, 0), 1.0, 1e-10);
  EXPECT_LT(out.norm() - 1.0, 1e-10);
}

TEST(TissueSystem, NonFiniteStateIsNumericalError) {
  auto m = gel();
  TissueSystem sys(m, exact(), 0.02);
  TissueState s = TissueState::at_rest(*m);
  s.x[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sys.assemble(s, Vec3::Zero()), NumericalError);
}

}  // namespace
}  // namespace needlesteer::fem
