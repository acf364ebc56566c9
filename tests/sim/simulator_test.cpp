#include "sim/simulator.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <thread>

#include "core/error.hpp"
#include "fem/beam_forces.hpp"
#include "fem/tissue_forces.hpp"
#include "sim/sim_fixture.hpp"

namespace needlesteer::sim {
namespace {

using test::SmallInsertion;

constexpr double kSpeed = 0.01;  // m/s base speed (fast, to keep the tests short)

struct Insertion {
  SmallInsertion setup;
  std::shared_ptr<const SimModel> model;
  std::unique_ptr<Simulator> sim;
  SimState state;

  explicit Insertion(const SmallInsertion& s = {}) : setup(s), model(s.model()) {
    sim = std::make_unique<Simulator>(model);
    state = sim->initial_state(setup.base_for_tip(0.0));
  }
  Pose base_at_step(int k) const { return setup.base_for_tip(kSpeed * setup.sim.dt * k); }
  StepReport advance() { return sim->step(state, base_at_step(state.step + 1)); }
};

bool same_state(const SimState& a, const SimState& b) {
  if (a.tissue.x != b.tissue.x || a.tissue.v != b.tissue.v || a.needle.v != b.needle.v) return false;
  for (std::size_t i = 0; i < a.needle.x.size(); ++i)
    if (a.needle.x[i] != b.needle.x[i] || a.needle.R[i] != b.needle.R[i]) return false;
  return a.shaft_points.size() == b.shaft_points.size() && a.punctured == b.punctured && a.depth == b.depth;
}

TEST(Simulator, StraightInsertionStaysStraightAddsPointsAndForceGrows) {
  Insertion ins;
  double force_mid = 0.0, force_end = 0.0;
  int puncture_step = -1;
  const int steps = 150;  // 30 mm of base travel
  for (int k = 0; k < steps; ++k) {
    const StepReport r = ins.advance();
    if (r.punctured_now) puncture_step = k;
    if (k == 100) force_mid = r.insertion_force;
    force_end = r.insertion_force;
    EXPECT_TRUE(r.solver_converged) << "step " << k;
  }
  ASSERT_GE(puncture_step, 0);
  const SimState& s = ins.state;
  ASSERT_TRUE(s.punctured);
  ASSERT_GT(s.depth, 0.015);  // guard: inserted far enough for two shaft points
  // Lateral tip deviation (issue 3: < 0.01 mm). The mesh is mirror symmetric about the two
  // planes through the axis, so the exact answer is 0; with the plain Kuhn split it was 0.07-0.3 mm
  // (the cell diagonals turned the entry dent sideways).
  EXPECT_LT(std::hypot(s.needle.tip().y(), s.needle.tip().z()), 1e-5);
  // A shaft point every constraint_spacing, created when the depth reached it.
  const double spacing = ins.setup.insertion.constraint_spacing;
  ASSERT_EQ(static_cast<int>(s.shaft_points.size()), 1 + static_cast<int>(std::floor(s.depth / spacing)));
  for (std::size_t i = 1; i < s.shaft_points.size(); ++i)
    EXPECT_NEAR(s.shaft_points[i].created_at_depth, i * spacing, kSpeed * ins.setup.sim.dt * 1.5);
  // Friction and cutting resist the insertion, more so deeper in.
  EXPECT_GT(force_mid, 0.0);
  EXPECT_GT(force_end, force_mid);
}

// simulation.free_motion auto: the exact PCG below 2000 free tissue nodes (the shipped studies'
// meshes: their results are the PCG ones), the factorized step from there (docs/results/2026-12-18-mesh-size.md).
TEST(Simulator, AutoFreeMotionIsPcgOnSmallMeshesFactorizedOnLarge) {
  for (const bool large : {false, true}) {
    SmallInsertion s;
    s.sim.refactor_every = 50;
    if (large) {  // 20 x 10 x 10 cells: 21 x 11 x 11 nodes, 2420 free
      s.mesh.cells_x = 20;
      s.mesh.cells_y = 10;
      s.mesh.cells_z = 10;
    }
    Insertion ins(s);
    ASSERT_EQ(ins.model->tissue().num_free_nodes() >= 2000, large);
    int pcg = 0;
    for (int k = 0; k < 5; ++k) pcg += ins.advance().pcg_iterations;
    if (large) EXPECT_EQ(pcg, 0);
    else EXPECT_GT(pcg, 0);
  }
}

// simulation.background_refactor: the factorization is switched in at a fixed step, so an
// insertion is bit-identical alone and beside another one on a second thread (the background
// threads then compete for the cores), and it is not the in-step scheme's (the test can fail).
TEST(Simulator, BackgroundRefactorizationIsTheSameAloneAndBesideAnotherTrial) {
  SmallInsertion s;
  s.sim.refactor_every = 6;
  s.sim.refactor_lag = 4;
  s.sim.background_refactor = BackgroundRefactor::kOn;
  const auto insert = [](const SmallInsertion& setup, int& switched) {
    Insertion ins(setup);
    switched = 0;
    for (int k = 0; k < 120; ++k) switched += ins.advance().refactorized;
    return ins.state;
  };
  int alone_switched = 0;
  const SimState alone = insert(s, alone_switched);
  ASSERT_TRUE(alone.punctured);
  EXPECT_EQ(alone_switched, 20);  // step 0 (in the step: nothing to solve with before), then 10, 16, ..., 118
  SimState a, b;
  int sa = 0, sb = 0;
  std::thread other([&] { b = insert(s, sb); });
  a = insert(s, sa);
  other.join();
  EXPECT_TRUE(same_state(a, alone));
  EXPECT_TRUE(same_state(b, alone));
  SmallInsertion in_step = s;
  in_step.sim.background_refactor = BackgroundRefactor::kOff;
  int switched_off = 0;
  const SimState off = insert(in_step, switched_off);
  EXPECT_FALSE(same_state(off, alone));
  EXPECT_LT((off.needle.tip() - alone.needle.tip()).norm(), 1e-8);  // m: the PCG solves the same steps
}

// The tip's material point is new every step; its compliance columns are the barycentric sum of
// its tet's node columns, each solved once per factorization. So between refactorizations a step
// solves only when the tip enters a tet with a node it has not met (the test fails if the tip's
// point were solved for in every step, as before).
TEST(Simulator, TipColumnsAreSolvedOnlyForTetNodesItHasNotMet) {
  SmallInsertion s;
  s.sim.refactor_every = 100000;  // one factorization for the whole insertion
  s.sim.refactor_rotation_threshold = 1e9;
  Insertion ins(s);
  int inside = 0, solving = 0;
  for (int k = 0; k < 150; ++k) {
    const bool punctured = ins.state.punctured;
    const StepReport r = ins.advance();
    if (!punctured) continue;
    ++inside;
    solving += r.compliance_points > 0;
    EXPECT_FALSE(r.refactorized) << "step " << k;
  }
  ASSERT_GE(inside, 80);  // guard: the tip is in the gel for most of the insertion
  EXPECT_LT(solving, inside / 4) << solving << " of " << inside << " steps solved for columns";
  // A step whose factor changed solves each point once and no node: the nodes follow one a step.
  SmallInsertion often = s;
  often.sim.refactor_every = 10;
  Insertion again(often);
  int refactorized = 0;
  for (int k = 0; k < 150; ++k) {
    const StepReport r = again.advance();
    if (!r.refactorized || !again.state.punctured) continue;
    ++refactorized;
    EXPECT_LE(r.compliance_points, r.n_points) << "step " << k;
  }
  EXPECT_GE(refactorized, 8);  // guard
}

TEST(Simulator, PunctureNeedsTheThresholdForce) {
  Insertion ins;
  const double threshold = ins.setup.insertion.puncture_force;
  double max_before = 0.0;
  for (int k = 0; k < 150 && !ins.state.punctured; ++k) {
    const StepReport r = ins.advance();
    if (r.punctured_now) EXPECT_GE(r.contact_force, threshold);
    else max_before = std::max(max_before, r.contact_force);
  }
  ASSERT_TRUE(ins.state.punctured);
  EXPECT_GT(max_before, 0.5 * threshold);  // guard: the surface was pressed before it gave way
  EXPECT_LT(max_before, threshold);
  EXPECT_EQ(ins.state.shaft_points.size(), 1u);
}

TEST(Simulator, DelassusOperatorIsSymmetricPositiveDefinite) {
  Insertion ins;
  for (int k = 0; k < 120; ++k) ins.advance();
  ins.sim->prepare(ins.state, ins.base_at_step(ins.state.step + 1));
  const Eigen::MatrixXd& W = ins.sim->problem().W;
  ASSERT_GE(W.rows(), 6);  // guard: tip + shaft rows
  EXPECT_LT((W - W.transpose()).norm(), 1e-12 * W.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(W);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

// insertion.shaft_lateral_stiffness k: a spring across the needle at each shaft point. On the
// same state the constraint operator differs from the rigid one by exactly 1/k on the shaft
// points' two lateral rows, and after the solve those rows obey the spring law: the gap left
// by the forces through the rigid operator, g_free + W_rigid lambda, is -lambda / k.
TEST(Simulator, ShaftLateralSpringAddsItsComplianceAndObeysItsLaw) {
  Insertion ins;
  for (int k = 0; k < 120; ++k) ins.advance();
  ASSERT_GE(ins.state.shaft_points.size(), 2u);  // guard: shaft points to act on
  test::SmallInsertion soft_setup;
  soft_setup.insertion.shaft_lateral_stiffness = 2e3;  // N/m
  Simulator soft(soft_setup.model());
  // A sideways base step, so that the lateral rows carry force.
  Pose base = ins.base_at_step(ins.state.step + 1);
  base.p.y() += 0.5e-3;
  SimState rigid_state = ins.state, soft_state = ins.state;
  ins.sim->prepare(rigid_state, base);
  soft.prepare(soft_state, base);
  const Eigen::MatrixXd W_rigid = ins.sim->problem().W;
  const ConstraintProblem& P = soft.problem();
  ASSERT_EQ(P.rows(), static_cast<int>(W_rigid.rows()));
  const double c = 1.0 / soft_setup.insertion.shaft_lateral_stiffness;
  Eigen::VectorXd added = Eigen::VectorXd::Zero(P.rows());
  std::vector<int> lateral_rows;
  const auto& points = soft.constraint_points();
  ASSERT_EQ(points.size(), P.blocks.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].kind == ConstraintPointKind::kShaft)
      for (int r = 0; r < 2; ++r) {
        added[P.blocks[i].first_row + r] = c;
        lateral_rows.push_back(P.blocks[i].first_row + r);
      }
  ASSERT_GE(lateral_rows.size(), 4u);
  EXPECT_LT((P.W - W_rigid - Eigen::MatrixXd(added.asDiagonal())).norm(), 1e-14 * W_rigid.norm());

  SimState next;
  const StepReport rep = soft.finish(soft_state, base, next);
  ASSERT_TRUE(rep.solver_converged);
  const Eigen::VectorXd& lambda = soft.forces();
  const Eigen::VectorXd gap = P.g_free + W_rigid * lambda;
  double largest = 0.0;
  for (int r : lateral_rows) {
    largest = std::max(largest, std::abs(lambda[r]));
    EXPECT_NEAR(gap[r], -c * lambda[r], 1e-6 * c * lambda.cwiseAbs().maxCoeff() + 1e-12) << "row " << r;
  }
  EXPECT_GT(largest, 1e-4);  // guard: the springs are loaded (N)
}

TEST(Simulator, FinishWithTheSamePoseEqualsTheFullStep) {
  Insertion ins;
  for (int k = 0; k < 110; ++k) ins.advance();
  ASSERT_TRUE(ins.state.punctured);
  const Pose next = ins.base_at_step(ins.state.step + 1);
  SimState full = ins.state;
  ins.sim->step(full, next);

  SimState start = ins.state, out;
  ins.sim->prepare(start, next);
  // Perturbed finishes from the same prepared step must not disturb the nominal one.
  SimState perturbed;
  const StepReport moved =
      ins.sim->finish(start, next.moved_by((Vec6() << 0, 1e-4, 0, 0, 0, 0.01).finished()), perturbed);
  ins.sim->finish(start, next, out);
  EXPECT_TRUE(same_state(out, full));
  EXPECT_GT(std::abs(perturbed.needle.tip().y() - out.needle.tip().y()), 1e-7);  // guard: the pose mattered
  EXPECT_GT(moved.n_constraints, 0);
}

// A step prepared at the pose it ends at (kBaseEndOnly: no base-response columns, what a
// model-free controller's step does) equals one prepared at the start pose and finished there
// through G (the same linear algebra, rounded otherwise); finishing it elsewhere is refused.
TEST(Simulator, AStepPreparedAtItsEndPoseEqualsOneFinishedThereThroughG) {
  Insertion ins;
  for (int k = 0; k < 110; ++k) ins.advance();
  ASSERT_TRUE(ins.state.punctured);
  const Pose from = ins.state.needle.base;
  const Pose to = ins.base_at_step(ins.state.step + 1).moved_by((Vec6() << 0, 2e-5, -1e-5, 0, 3e-4, 0).finished());
  SimState via_g = ins.state, direct = ins.state;
  ins.sim->prepare(via_g, from);
  ins.sim->finish(via_g, to, via_g);
  ins.sim->prepare(direct, to, Simulator::FinishAt::kBaseEndOnly);
  EXPECT_THROW(ins.sim->finish(direct, from, ins.state), InvariantError);
  StepLinearization lin;
  EXPECT_THROW(ins.sim->linearize(direct, lin), InvariantError);
  ins.sim->finish(direct, to, direct);
  const double scale = (via_g.needle.tip() - ins.state.needle.tip()).norm();
  ASSERT_GT(scale, 1e-5);  // guard: the step moved the tip (m)
  EXPECT_LT((direct.needle.tip() - via_g.needle.tip()).norm(), 1e-12 * scale + 1e-15);
  EXPECT_LT((direct.tissue.x - via_g.tissue.x).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT((direct.needle.v - via_g.needle.v).lpNorm<Eigen::Infinity>(),
            1e-10 * via_g.needle.v.lpNorm<Eigen::Infinity>());
  EXPECT_GT((from.p - to.p).norm(), 1e-5);  // guard: the end pose is not the start pose
}

TEST(Simulator, SaveRestoreGivesABitIdenticalContinuation) {
  Insertion ins;
  for (int k = 0; k < 100; ++k) ins.advance();
  const SimState saved = ins.state;
  for (int k = 0; k < 15; ++k) ins.advance();
  const SimState first = ins.state;
  ins.state = saved;
  for (int k = 0; k < 15; ++k) ins.advance();
  EXPECT_TRUE(same_state(ins.state, first));
  EXPECT_GT((first.tissue.x - saved.tissue.x).norm(), 1e-6);  // guard: it moved
}

TEST(Simulator, RigidMotionOfClampAndBaseMovesEverythingRigidly) {
  SmallInsertion setup;
  setup.material.rayleigh_mass = 0.0;  // mass damping would brake a uniform velocity
  Insertion ins(setup);
  const Vec3 vel(0.0, 0.002, -0.001);  // m/s
  SimState& s = ins.state;
  for (int i = 0; i < ins.model->tissue().num_nodes(); ++i) s.tissue.v.segment<3>(3 * i) = vel;
  for (int i = 0; i < ins.model->needle().nodes(); ++i) s.needle.v.segment<3>(6 * i) = vel;
  const SimState start = s;
  const double h = setup.sim.dt;
  const int steps = 20;
  for (int k = 1; k <= steps; ++k) {
    ins.sim->set_clamp_pose(s, {vel * h * k, Mat3::Identity()});
    const Pose base{start.needle.base.p + vel * h * k, Mat3::Identity()};
    ins.sim->step(s, base);
  }
  const Vec3 shift = vel * h * steps;
  ASSERT_GT(shift.norm(), 1e-4);
  for (int i = 0; i < ins.model->tissue().num_nodes(); ++i)
    EXPECT_LT((s.tissue.x.segment<3>(3 * i) - start.tissue.x.segment<3>(3 * i) - shift).norm(), 1e-9);
  for (std::size_t i = 0; i < s.needle.x.size(); ++i)
    EXPECT_LT((s.needle.x[i] - start.needle.x[i] - shift).norm(), 1e-9);
}

TEST(Simulator, NonFiniteInputIsANumericalError) {
  Insertion ins;
  for (int k = 0; k < 5; ++k) ins.advance();
  SimState bad = ins.state;
  bad.tissue.x[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ins.sim->step(bad, ins.base_at_step(6)), NumericalError);
  SimState ok = ins.state;
  Pose nan_pose = ins.base_at_step(6);
  nan_pose.p.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ins.sim->step(ok, nan_pose), NumericalError);
}

/// Kinetic + elastic energy of tissue and needle (J); the needle's kinetic part from lumped
/// translational node masses.
double total_energy(const SmallInsertion& setup, const SimModel& model, const SimState& s) {
  const TissueModel& t = model.tissue();
  double e = strain_energy(t, s.tissue.x, s.tissue.rotations);
  for (int i = 0; i < t.num_nodes(); ++i) e += 0.5 * t.lumped_mass()[i] * s.tissue.v.segment<3>(3 * i).squaredNorm();
  e += beam_elastic_energy(model.needle(), s.needle);
  const double r = setup.needle.outer_radius, ri = setup.needle.inner_radius;
  const double node_mass =
      setup.needle.density * M_PI * (r * r - ri * ri) * setup.needle.length / (setup.needle.nodes - 1);
  for (int i = 1; i < model.needle().nodes(); ++i) e += 0.5 * node_mass * s.needle.v.segment<3>(6 * i).squaredNorm();
  return e;
}

// 10^4 steps (200 s of simulated time): an insertion to 20 mm, then the base held still while the
// punctured gel settles. The step is dissipative (implicit Euler, Rayleigh damping, friction)
// and nothing works on the system with the base held, so the energy must not rise from one step
// to the next, beyond round-off.
TEST(Simulator, TenThousandStepsWithoutEnergyBlowUp) {
  SmallInsertion setup;
  setup.sim.refactor_every = 50;  // the production reuse path (PCG between factorizations)
  Insertion ins(setup);
  int k = 0;
  for (; ins.state.depth < 0.02; ++k) {
    ASSERT_LT(k, 400);
    ins.advance();
  }
  const Pose hold = ins.base_at_step(ins.state.step);
  const double e_inserted = total_energy(setup, *ins.model, ins.state);
  ASSERT_GT(e_inserted, 1e-6);  // guard: the insertion stored energy (J)
  double e_max = 0.0, e_prev = e_inserted, rise = 0.0, e_at_9000 = 0.0;
  for (; k < 10000; ++k) {
    const StepReport r = ins.sim->step(ins.state, hold);
    ASSERT_TRUE(r.solver_converged) << "step " << k;
    const double e = total_energy(setup, *ins.model, ins.state);
    e_max = std::max(e_max, e);
    rise = std::max(rise, e - e_prev);  // largest one-step increase
    e_prev = e;
    if (k == 9000) e_at_9000 = e;
  }
  // Measured: the largest one-step rise 5e-18 J (3e-14 of e_inserted, round-off), the energy
  // after 10^4 steps 0.979 e_inserted, unchanged since step 9000 to 1.4e-15.
  EXPECT_LE(rise, 3e-13 * e_inserted);  // never climbs, step to step (dissipative step)
  EXPECT_LE(e_max, (1.0 + 3e-13) * e_inserted);
  EXPECT_LT(e_prev, 0.995 * e_inserted);                        // dissipated: the punctured gel settled from moving
  EXPECT_LT(std::abs(e_prev - e_at_9000), 1e-12 * e_inserted);  // and stays settled
  EXPECT_TRUE(ins.state.punctured);
  EXPECT_LT(ins.state.tissue.v.cwiseAbs().maxCoeff(), 1e-6);  // settled (m/s)
}

TEST(Simulator, AbsurdStepIsANumericalError) {
  SmallInsertion setup;
  Insertion ins(setup);
  for (int k = 0; k < 80; ++k) ins.advance();  // punctured, inside
  ASSERT_TRUE(ins.state.punctured);
  // Yank the base sideways by far more than the gel's size in one step: elements invert.
  Pose yank = ins.base_at_step(81);
  yank.p += Vec3(0.0, 0.5, 0.0);
  EXPECT_THROW(for (int k = 0; k < 5; ++k) ins.sim->step(ins.state, yank), NumericalError);
}

}  // namespace
}  // namespace needlesteer::sim

namespace needlesteer::sim {
namespace {

// On a mesh coarser than constraint_spacing the shaft points are one element size apart (the
// edge of the regular tet of the element's volume), and each stands for that length of shaft.
TEST(Simulator, ShaftPointsAreOneElementSizeApartWhereTheMeshIsCoarser) {
  test::SmallInsertion coarse;
  coarse.mesh.cells_y = 2;  // 10 x 15 x 15 mm cells: tets of 375 mm^3, size 14.7 mm > 10 mm
  coarse.mesh.cells_z = 2;
  Insertion ins(coarse);
  for (int k = 0; k < 200; ++k) ins.advance();
  const SimState& s = ins.state;
  ASSERT_GE(s.shaft_points.size(), 3u);  // guard: inserted past two spacings (38 mm)
  const double size = std::cbrt(6.0 * std::sqrt(2.0) * 0.01 * 0.015 * 0.015 / 6.0);
  ASSERT_GT(size, coarse.insertion.constraint_spacing);
  for (std::size_t i = 0; i < s.shaft_points.size(); ++i) {
    EXPECT_NEAR(s.shaft_points[i].spacing, size, 1e-12) << i;
    if (i > 0) {
      EXPECT_NEAR(s.shaft_points[i].created_at_depth, i * size, kSpeed * coarse.sim.dt * 1.5) << i;
    }
  }
  // spacing_elements 0: constraint_spacing alone, as before.
  coarse.insertion.spacing_elements = 0.0;
  Insertion dense(coarse);
  for (int k = 0; k < 200; ++k) dense.advance();
  EXPECT_EQ(dense.state.shaft_points.size(), 1 + static_cast<std::size_t>(std::floor(dense.state.depth / 0.01)));
  EXPECT_GT(dense.state.shaft_points.size(), s.shaft_points.size());
}

// The shaft friction obeys the Coulomb law at every shaft point of every step of a bending
// insertion: the axial force within shaft_grip * spacing + mu |lateral force|, on that bound
// and opposing the slip where the point slides, and no slip where it is inside the bound.
TEST(Simulator, ShaftFrictionObeysTheCoulombLawAtEveryPoint) {
  Insertion ins;
  const InsertionConfig& c = ins.setup.insertion;
  int sliding = 0, lateral_loaded = 0;
  for (int k = 1; k <= 200; ++k) {
    Pose base = ins.base_at_step(ins.state.step + 1);
    base = base.moved_by((Vec6() << 0, 0, 0, 0, 0, 2e-4 * k).finished());  // the base turns: the needle bends
    const StepReport r = ins.sim->step(ins.state, base);
    ASSERT_TRUE(r.solver_converged) << "step " << k;
    const ConstraintProblem& P = ins.sim->problem();
    const Eigen::VectorXd& lambda = ins.sim->forces();
    const Eigen::VectorXd gap = P.g_free + P.W * lambda;
    const auto& points = ins.sim->constraint_points();
    for (std::size_t b = 0; b < P.blocks.size(); ++b) {
      if (points[b].kind != ConstraintPointKind::kShaft) continue;
      const ConstraintBlock& blk = P.blocks[b];
      ASSERT_EQ(blk.kind, BlockKind::kLateralFriction);
      const int r0 = blk.first_row;
      const double lateral = lambda.segment<2>(r0).norm(), axial = lambda[r0 + 2], slip = gap[r0 + 2];
      const double bound = c.shaft_grip * c.constraint_spacing + c.friction_coefficient * lateral;
      EXPECT_NEAR(blk.bound_constant, c.shaft_grip * c.constraint_spacing, 1e-15);
      EXPECT_LE(std::abs(axial), bound * (1 + 1e-7)) << "step " << k << " block " << b;
      if (std::abs(slip) > 1e-9) {  // sliding: on the bound, against the slip
        ++sliding;
        EXPECT_NEAR(std::abs(axial), bound, 1e-6 * bound) << "step " << k << " block " << b;
        EXPECT_LT(axial * slip, 0.0) << "step " << k << " block " << b;
      } else {
        EXPECT_LE(std::abs(axial), bound * (1 + 1e-7));
      }
      if (std::abs(axial) < bound * (1 - 1e-6)) {
        EXPECT_LT(std::abs(slip), 1e-9) << "sticks: no slip";
      }
      lateral_loaded += lateral > 1e-3 ? 1 : 0;
    }
  }
  EXPECT_GT(sliding, 100);        // guard: points slid
  EXPECT_GT(lateral_loaded, 50);  // guard: the bend loaded the lateral rows (the mu part of the bound)
}

}  // namespace
}  // namespace needlesteer::sim
