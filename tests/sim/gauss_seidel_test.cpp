#include "sim/gauss_seidel.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/error.hpp"

namespace needlesteer::sim {
namespace {

// A 3-point chain: coupled SPD W (m/N) with lateral-friction blocks.
ConstraintProblem chain_problem(double mu) {
  ConstraintProblem p;
  const int m = 9;
  p.W = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < m; ++i) {
    p.W(i, i) = 2e-3;
    if (i + 1 < m) p.W(i, i + 1) = p.W(i + 1, i) = -0.5e-3;
  }
  p.g_free.resize(m);
  p.g_free << 1e-3, -2e-3, 3e-3, 0.5e-3, 0.0, -1e-3, 2e-3, 1e-3, 0.2e-3;
  for (int b = 0; b < 3; ++b) p.blocks.push_back({BlockKind::kLateralFriction, 3 * b, 3, 0.0, mu});
  return p;
}

// Solves `p` with `s` from lambda = 0; the forces land in `lambda`.
GaussSeidelReport solve_from_zero(const ConstraintProblem& p, Eigen::VectorXd& lambda, const GaussSeidelSettings& s) {
  lambda = Eigen::VectorXd::Zero(p.rows());
  GaussSeidelSolver pgs;
  return pgs.solve(p, lambda, s);
}

// Checks the lateral-friction law of every block of `p` at `lambda` and returns how many slide:
// the axial force stays within its bound c + mu |lateral| (relative slack `slack`); with
// `closed_gaps`, a sliding block's force opposes its slip, a sticking block's axial gap is closed
// and every block's lateral gaps are closed.
int check_friction_law(const ConstraintProblem& p, const Eigen::VectorXd& lambda, double slack, bool closed_gaps) {
  const Eigen::VectorXd g = p.g_free + p.W * lambda;
  int sliding = 0;
  for (const ConstraintBlock& b : p.blocks) {
    const int r = b.first_row;
    const double bound = b.bound_constant + b.friction_coefficient * lambda.segment<2>(r).norm();
    EXPECT_LE(std::abs(lambda[r + 2]), bound * (1 + slack)) << "block at row " << r;
    const bool slides = std::abs(lambda[r + 2]) >= bound * (1 - 1e-9);
    sliding += slides;
    if (!closed_gaps) continue;
    if (slides) {
      EXPECT_LE(lambda[r + 2] * g[r + 2], 0.0) << "block at row " << r;  // friction opposes the slip
    } else {
      EXPECT_NEAR(g[r + 2], 0.0, 1e-12) << "block at row " << r;
    }
    EXPECT_NEAR(g[r], 0.0, 1e-12) << "block at row " << r;
    EXPECT_NEAR(g[r + 1], 0.0, 1e-12) << "block at row " << r;
  }
  return sliding;
}

TEST(GaussSeidel, FrictionSlidesAndSticksAndRespectsBound) {
  const ConstraintProblem p = chain_problem(0.2);
  Eigen::VectorXd lambda;
  EXPECT_TRUE(solve_from_zero(p, lambda, {.tolerance = 1e-13}).converged);
  for (int b = 0; b < 3; ++b)
    ASSERT_GT(0.2 * lambda.segment<2>(3 * b).norm(), 0.01);  // guard: non-trivial lateral forces
  EXPECT_GE(check_friction_law(p, lambda, 1e-12, true), 1);
}

TEST(GaussSeidel, LargeFrictionSticksEverywhere) {
  const ConstraintProblem p = chain_problem(100.0);
  Eigen::VectorXd lambda;
  solve_from_zero(p, lambda, {.tolerance = 1e-13});
  const Eigen::VectorXd direct = p.W.ldlt().solve(-p.g_free);
  EXPECT_LT((lambda - direct).norm(), 1e-9 * direct.norm());
}

TEST(GaussSeidel, WarmStartFromSolutionConvergesImmediately) {
  const ConstraintProblem p = chain_problem(0.2);
  Eigen::VectorXd lambda;
  const GaussSeidelSettings s{.tolerance = 1e-10, .direct_start = false};  // the sweeps' own warm start
  const auto cold = solve_from_zero(p, lambda, s);
  GaussSeidelSolver pgs;
  const auto warm = pgs.solve(p, lambda, s);
  EXPECT_GE(cold.iterations, 2);
  EXPECT_LE(warm.iterations, 1);
}

// Strongly coupled rows (a stiff chain: W = h^2 J A^-1 J^T of points along a beam is of this
// kind): plain sweeps crawl, the active-set direct stage lands on the solution.
TEST(GaussSeidel, DirectStageSolvesIllConditionedFrictionInFewSweeps) {
  const int nb = 8, m = 3 * nb;
  ConstraintProblem p;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j) B(i, j) = 1e-2;  // smooth, nearly rank deficient
  p.W = B * B.transpose() + 2e-6 * Eigen::MatrixXd::Identity(m, m);
  p.g_free.resize(m);
  for (int i = 0; i < m; ++i) p.g_free[i] = 1e-4 * std::sin(1.3 * i) + (i % 3 == 2 ? 3e-4 : 0.0);
  for (int b = 0; b < nb; ++b) p.blocks.push_back({BlockKind::kLateralFriction, 3 * b, 3, 0.01, 0.3});
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(p.W);
  ASSERT_GT(es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff(), 500.0);  // guard: ill conditioned

  Eigen::VectorXd ref;
  const auto slow = solve_from_zero(p, ref, {.max_iterations = 200000, .tolerance = 1e-13, .direct_start = false});
  ASSERT_TRUE(slow.converged);
  EXPECT_GT(slow.iterations, 100) << slow.iterations;

  Eigen::VectorXd lambda;
  const auto rep = solve_from_zero(p, lambda, {.tolerance = 1e-10});
  EXPECT_TRUE(rep.converged);
  EXPECT_LE(rep.iterations, 3);
  EXPECT_LT((lambda - ref).norm(), 1e-6 * ref.norm());
  EXPECT_GE(check_friction_law(p, lambda, 1e-12, false), 1);  // guard: the laws were active
}

/// A constraint problem stored by tests/sim/data: "m nblocks", a line per block "kind first_row
/// size bound_constant mu", W (m rows), g_free, the warm start.
ConstraintProblem load_problem(const std::string& name, Eigen::VectorXd& warm) {
  std::ifstream in(std::string(NEEDLESTEER_SOURCE_DIR) + "/tests/sim/data/" + name);
  int m = 0, nb = 0;
  in >> m >> nb;
  ConstraintProblem p;
  for (int b = 0; b < nb; ++b) {
    int kind = 0;
    ConstraintBlock blk{};
    in >> kind >> blk.first_row >> blk.size >> blk.bound_constant >> blk.friction_coefficient;
    blk.kind = static_cast<BlockKind>(kind);
    p.blocks.push_back(blk);
  }
  p.W.resize(m, m);
  p.g_free.resize(m);
  warm.resize(m);
  for (int i = 0; i < m * m; ++i) in >> p.W(i / m, i % m);
  for (int i = 0; i < m; ++i) in >> p.g_free[i];
  for (int i = 0; i < m; ++i) in >> warm[i];
  if (!in) throw std::runtime_error("cannot read tests/sim/data/" + name);
  return p;
}

TEST(GaussSeidel, DirectStageSettlesSlowSlidingBoundsOfARealStep) {
  // gel_straight, open-loop trial 8, step 2127 (9 shaft points, all sliding, 84 mm deep): the
  // bounds mu |lateral| feed back on the lateral rows and the direct stage's fixed point on them
  // converges linearly (about 0.45 a round). It needed more than 30 rounds; the stage gave up
  // and the sweeps crawled from the warm start to their 1000-iteration cap (residual 4e-6).
  Eigen::VectorXd warm;
  const ConstraintProblem p = load_problem("pgs_sliding_bounds_gel_step.txt", warm);
  ASSERT_EQ(p.rows(), 30);
  GaussSeidelSolver pgs;
  GaussSeidelSettings s;  // the simulator's defaults: 1000 sweeps, tolerance 1e-8
  Eigen::VectorXd lambda = warm;
  const auto rep = pgs.solve(p, lambda, s);
  EXPECT_TRUE(rep.converged) << rep.iterations << " " << rep.residual;
  EXPECT_LE(rep.iterations, 2);
  // The lateral rows closed (the gaps are ~1e-5 m before); the slow case: every axial row on its bound.
  EXPECT_EQ(check_friction_law(p, lambda, 1e-9, true), 10);

  // Without the direct stage the sweeps do not get there within the cap.
  GaussSeidelSettings sweeps = s;
  sweeps.direct_start = false;
  Eigen::VectorXd slow = warm;
  EXPECT_FALSE(pgs.solve(p, slow, sweeps).converged);
}

// The held set (iso-constraint's probes): the solution's own set gives the solution back; small
// changes of the gaps keep to the same solution as a solve; across a stick/slip switch the held
// forces stay on their branch, an affine function of the gaps (mu = 0: constant bounds), where
// the solve bends at the switch.
TEST(GaussSeidel, HeldSetReproducesTheSolutionAndStaysOnItsBranch) {
  const GaussSeidelSettings tight{.tolerance = 1e-14};
  for (const double mu : {0.2, 0.0}) {
    ConstraintProblem p = chain_problem(mu);
    for (auto& b : p.blocks) b.bound_constant = 1.0;  // N
    Eigen::VectorXd lambda;
    solve_from_zero(p, lambda, tight);
    ActiveSet set;
    GaussSeidelSolver::active_set_of(p, lambda, set);
    int sliding = 0;
    for (const signed char s : set) sliding += s != 0;
    ASSERT_GE(sliding, 1) << mu;  // guard: both kinds of rows
    ASSERT_LE(sliding, 2) << mu;
    GaussSeidelSolver held;
    Eigen::VectorXd again = Eigen::VectorXd::Zero(p.rows());
    ASSERT_TRUE(held.solve_with_set(p, again, set));
    EXPECT_LT((again - lambda).norm(), 1e-10 * lambda.norm()) << mu;

    // A small change of the gaps: the same set, the same forces as a solve.
    ConstraintProblem q = p;
    for (int i = 0; i < q.rows(); ++i) q.g_free[i] += 1e-6 * std::cos(2.0 * i);
    Eigen::VectorXd solved;
    solve_from_zero(q, solved, tight);
    ActiveSet q_set;
    GaussSeidelSolver::active_set_of(q, solved, q_set);
    ASSERT_EQ(q_set, set) << mu;  // guard: the change is small
    Eigen::VectorXd kept = lambda;
    ASSERT_TRUE(held.solve_with_set(q, kept, set));
    EXPECT_LT((kept - solved).norm(), 1e-10 * solved.norm()) << mu;
  }

  // Across a switch: push a sticking block's axial gap until the solve makes it slide.
  ConstraintProblem p = chain_problem(0.0);
  for (auto& b : p.blocks) b.bound_constant = 1.0;
  Eigen::VectorXd lambda;
  solve_from_zero(p, lambda, tight);
  ActiveSet set;
  GaussSeidelSolver::active_set_of(p, lambda, set);
  int row = -1;
  for (const auto& b : p.blocks)
    if (set[b.first_row + 2] == 0) row = b.first_row + 2;
  ASSERT_GE(row, 0);
  auto forces = [&](double t, bool hold) {
    ConstraintProblem q = p;
    q.g_free[row] += t;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(q.rows());
    GaussSeidelSolver s;
    if (hold) EXPECT_TRUE(s.solve_with_set(q, f, set));
    else s.solve(q, f, tight);
    return f;
  };
  const double t = 4e-3;  // m: about 2 N more on a 2e-3 m/N row
  const Eigen::VectorXd solved_bend = forces(t, false) - 2.0 * forces(0.0, false) + forces(-t, false);
  const Eigen::VectorXd held_bend = forces(t, true) - 2.0 * forces(0.0, true) + forces(-t, true);
  ASSERT_GT(solved_bend.norm(), 0.1 * lambda.norm());  // guard: the solve switched within +-t
  EXPECT_LT(held_bend.norm(), 1e-10 * lambda.norm());
}

// An open contact held open stays at zero force where the solve would push.
TEST(GaussSeidel, HeldOpenContactStaysOpen) {
  ConstraintProblem p;
  p.W = Eigen::MatrixXd::Identity(2, 2) * 1e-3;
  p.g_free = Eigen::Vector2d(-2e-3, 1e-3);
  p.blocks = {{BlockKind::kContact, 0, 1}, {BlockKind::kContact, 1, 1}};
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(2);
  GaussSeidelSolver pgs;
  pgs.solve(p, lambda, {});
  ActiveSet set;
  GaussSeidelSolver::active_set_of(p, lambda, set);
  EXPECT_EQ(set, (ActiveSet{0, 1}));
  p.g_free[1] = -1e-3;  // now it would close
  ASSERT_TRUE(pgs.solve_with_set(p, lambda, set));
  EXPECT_NEAR(lambda[0], 2.0, 1e-12);
  EXPECT_EQ(lambda[1], 0.0);
  pgs.solve(p, lambda, {});
  EXPECT_NEAR(lambda[1], 1.0, 1e-12);  // the solve pushes
}

TEST(GaussSeidel, IterationCapIsReported) {
  Eigen::VectorXd lambda;
  const auto rep =
      solve_from_zero(chain_problem(0.2), lambda, {.max_iterations = 1, .tolerance = 1e-15, .direct_start = false});
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_FALSE(rep.converged);
  EXPECT_GT(rep.residual, 1e-15);
}

TEST(GaussSeidel, ContactSeparatesOrPushes) {
  ConstraintProblem p;
  p.W = Eigen::MatrixXd::Identity(2, 2) * 1e-3;
  p.g_free = Eigen::Vector2d(-2e-3, 1e-3);
  p.blocks = {{BlockKind::kContact, 0, 1}, {BlockKind::kContact, 1, 1}};
  Eigen::VectorXd lambda = Eigen::VectorXd::Constant(2, 5.0);  // a bad warm start
  GaussSeidelSolver pgs;
  pgs.solve(p, lambda, {});
  EXPECT_NEAR(lambda[0], 2.0, 1e-12);
  EXPECT_EQ(lambda[1], 0.0);
}

TEST(GaussSeidel, SingularBlockAndNaNAreNumericalErrors) {
  ConstraintProblem p;
  p.W = Eigen::MatrixXd::Zero(3, 3);
  p.g_free = Eigen::Vector3d(1e-3, 0, 0);
  p.blocks = {{BlockKind::kBilateral, 0, 3}};
  Eigen::VectorXd lambda;
  GaussSeidelSolver pgs;
  EXPECT_THROW(pgs.solve(p, lambda, {}), NumericalError);
  p.W = Eigen::MatrixXd::Identity(3, 3);
  p.g_free[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(pgs.solve(p, lambda, {}), NumericalError);
}

}  // namespace
}  // namespace needlesteer::sim
