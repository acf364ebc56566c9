#include "control/iso_constraint_controller.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "control/damped_least_squares.hpp"
#include "control/jacobian_test_probes.hpp"
#include "core/error.hpp"

namespace needlesteer::control {
namespace {

using test::setup_with;

TEST(IsoConstraint, AStepReducesTheObjectiveOnTheGel) {
  test::PreparedGelStep gel;
  ASSERT_TRUE(gel.state.punctured);
  const ObjectiveWeights w;
  ControllerConfig cfg;
  cfg.kind = "iso-constraint";
  auto c = make_controller(cfg, setup_with(1.0, 10.0));  // limits out of the way
  EXPECT_EQ(c->name(), "iso-constraint");
  const Vec6 d = c->command(gel.context(w));
  const double held = weighted_objectives(gel.evaluate(gel.base), w).norm();
  const double moved = weighted_objectives(gel.evaluate(gel.base.moved_by(d)), w).norm();
  ASSERT_GT(held, 1e-3);  // guard: there is something to reduce (target ~5 mm away)
  EXPECT_LT(moved, 0.8 * held) << "held " << held << " moved " << moved << " d " << d.transpose();
}

TEST(IsoConstraint, ObjectivesAreZeroWhenAlignedByConstructionAndTheCommandVanishes) {
  // Tip on the target, trajectory tangent along the needle, entry point on the shaft.
  test::RigidNeedleProbe rigid;
  const Pose x{Vec3(0.01, 0.02, 0.03), so3_exp(Vec3(0.1, -0.2, 0.3))};
  const Vec3 axis = x.R.col(0);
  rigid.ref.target = x.p + rigid.length * axis;
  rigid.ref.target_tangent = 3.0 * axis;
  rigid.ref.entry_point = x.p + 0.4 * rigid.length * axis;
  const Objectives o = rigid.evaluate(x);
  EXPECT_LT(o.vector().norm(), 1e-15);
  IsoConstraintController c(IsoConstraintConfig{}, ObjectiveWeights{}, setup_with(5e-3, 0.2));
  ControlContext ctx;
  ctx.eef = x;
  ctx.probe = &rigid;
  const Vec6 d = c.command(ctx);
  // Only the angles' kink at 0 leaves an O(perturbation) residue in the centre estimate.
  EXPECT_LT(d.head<3>().norm(), 1e-2 * 5e-3 * 0.02);
  EXPECT_LT(d.tail<3>().norm(), 1e-2 * 0.2 * 0.02);
}

TEST(IsoConstraint, SpeedLimitsAndGainAreApplied) {
  test::RigidNeedleProbe rigid;
  rigid.ref.target = Vec3(0.2, 0.05, 0.0);  // far: the unlimited step is large
  rigid.ref.target_tangent = Vec3(1, 0.3, 0);
  rigid.ref.entry_point = Vec3(0.05, 0.0, 0.0);
  ControlContext ctx;
  ctx.probe = &rigid;
  IsoConstraintConfig cfg;
  IsoConstraintController limited(cfg, ObjectiveWeights{}, setup_with(5e-3, 0.2));
  const Vec6 d = limited.command(ctx);
  // The trust region: the step reaches the tighter of the two limits (to the bisection's 1e-3).
  EXPECT_LE(d.head<3>().norm(), 5e-3 * 0.02 * (1 + 1e-12));
  EXPECT_LE(d.tail<3>().norm(), 0.2 * 0.02 * (1 + 1e-12));
  EXPECT_NEAR(test::reach(d, setup_with(5e-3, 0.2)), 1.0, 2e-3);

  IsoConstraintController free(cfg, ObjectiveWeights{}, setup_with(100.0, 100.0));
  const Vec6 full = free.command(ctx);
  cfg.solve.gain = 0.25;
  IsoConstraintController quarter(cfg, ObjectiveWeights{}, setup_with(100.0, 100.0));
  ASSERT_GT(full.norm(), 1e-3);  // guard: unlimited and non-trivial
  EXPECT_LT((quarter.command(ctx) - 0.25 * full).norm(), 1e-12 * full.norm());
}

/// Records the base poses it is asked about (and how many with the constraint set held).
struct RecordingProbe final : ObjectiveProbe {
  test::RigidNeedleProbe inner;
  mutable std::vector<Pose> asked;
  mutable int held = 0;
  /// A target ahead and off the axis, the path tangent tilted towards it.
  RecordingProbe() {
    inner.ref.target = Vec3(0.2, 0.01, 0.0);
    inner.ref.target_tangent = Vec3(1, 0.05, 0);
  }
  Objectives evaluate(const Pose& eef) const override {
    asked.push_back(eef);
    return inner.evaluate(eef);
  }
  Objectives evaluate_held(const Pose& eef) const override {
    ++held;
    return evaluate(eef);
  }
  /// Mean position of the poses asked since the last call (the operating point of the 12).
  Vec3 centre() const {
    Vec3 c = Vec3::Zero();
    for (const Pose& p : asked) c += p.p;
    c /= static_cast<double>(asked.size());
    asked.clear();
    return c;
  }
};

TEST(IsoConstraint, LinearizesAboutTheLastIncrementOrTheHeldPose) {
  RecordingProbe probe;
  probe.inner.ref.entry_point = Vec3(0.05, 0.0, 0.0);
  ControlContext ctx;
  ctx.probe = &probe;
  for (const LinearizeAt at : {LinearizeAt::kPreviousStep, LinearizeAt::kCurrentPose}) {
    IsoConstraintConfig cfg;
    cfg.linearize_at = at;
    IsoConstraintController c(cfg, ObjectiveWeights{}, setup_with(5e-3, 0.2));
    ctx.eef = Pose{};
    const Vec6 first = c.command(ctx);
    EXPECT_LT(probe.centre().norm(), 1e-15) << static_cast<int>(at) << ": nothing commanded yet, the held pose";
    ASSERT_GT(first.head<3>().norm(), 1e-5);  // guard: it moves
    ctx.eef = ctx.eef.moved_by(first);        // the ideal robot went there
    const Vec6 second = c.command(ctx);
    const Vec3 expected = at == LinearizeAt::kPreviousStep ? ctx.eef.moved_by(first).p : ctx.eef.p;
    EXPECT_LT((probe.centre() - expected).norm(), 1e-12) << static_cast<int>(at);
    // Either way the commanded increment (not the correction from the operating point) meets the limits.
    EXPECT_LE(second.head<3>().norm(), 5e-3 * 0.02 * (1 + 1e-12)) << static_cast<int>(at);
  }
}

TEST(IsoConstraint, HeldProbesSolveOnceAtTheOperatingPointThenHoldItsSet) {
  RecordingProbe probe;
  ControlContext ctx;
  ctx.probe = &probe;
  for (const ProbeSet set : {ProbeSet::kHeld, ProbeSet::kSolved}) {
    IsoConstraintConfig cfg;
    cfg.probe_set = set;
    IsoConstraintController c(cfg, ObjectiveWeights{}, setup_with(5e-3, 0.2));
    c.executed(axis_increment(0, 4e-5));
    probe.asked.clear();
    probe.held = 0;
    c.command(ctx);
    const bool held = set == ProbeSet::kHeld;
    EXPECT_EQ(probe.asked.size(), held ? 13u : 12u);
    EXPECT_EQ(probe.held, held ? 12 : 0);
    if (held) {  // solved at the operating point
      EXPECT_LT((probe.asked.front().p - Vec3(4e-5, 0, 0)).norm(), 1e-18);
    }
  }
}

// step_filter f: Delta X = p + f (Delta X_ls - p), p the previous increment; a steady increment
// (the least-squares step equal to p) passes unscaled, where solve.gain would scale it.
TEST(IsoConstraint, StepFilterMovesPartWayFromThePreviousIncrement) {
  RecordingProbe probe;
  ControlContext ctx;
  ctx.probe = &probe;
  const Vec6 p = axis_increment(0, 4e-5) + axis_increment(4, 1e-3);
  IsoConstraintConfig cfg;
  IsoConstraintController full(cfg, ObjectiveWeights{}, setup_with(100.0, 100.0));
  cfg.step_filter = 0.3;
  IsoConstraintController filtered(cfg, ObjectiveWeights{}, setup_with(100.0, 100.0));
  full.executed(p);
  filtered.executed(p);
  const Vec6 ls = full.command(ctx), f = filtered.command(ctx);
  ASSERT_GT((ls - p).norm(), 1e-4);  // guard: the least-squares step changes the increment
  EXPECT_LT((f - (p + 0.3 * (ls - p))).norm(), 1e-12 * ls.norm());
  cfg.step_filter = 0.0;
  EXPECT_THROW(IsoConstraintController(cfg, ObjectiveWeights{}, setup_with(5e-3, 0.2)), InputError);
}

TEST(IsoConstraint, NeedsAProbeAndPositivePerturbations) {
  IsoConstraintController c(IsoConstraintConfig{}, ObjectiveWeights{}, setup_with(5e-3, 0.2));
  EXPECT_THROW(c.command(ControlContext{}), NumericalError);
  IsoConstraintConfig bad;
  bad.rotation_step = 0.0;
  EXPECT_THROW(IsoConstraintController(bad, ObjectiveWeights{}, setup_with(5e-3, 0.2)), InputError);
}

TEST(BoundedLeastSquares, FitsTheLimitsAndBeatsTheScaledStep) {
  std::srand(7);  // Eigen's Random draws from std::rand: the same matrices whatever ran before
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(8, 6);
  J.col(0) *= 100.0;  // one well observed direction, the others weak (as after puncture)
  const Eigen::VectorXd e = Eigen::VectorXd::Random(8);
  InverseSolveConfig c;
  c.damping = 1e-3;
  const double P = 1e-4, R = 4e-3;
  const Vec6 x = bounded_least_squares(J, e, c, P, R);
  const double reach = std::max(x.head<3>().norm() / P, x.tail<3>().norm() / R);
  EXPECT_NEAR(reach, 1.0, 2e-3);
  // The damped step shrunk to the same reach is worse: the trust region picks the direction too.
  Vec6 scaled = damped_least_squares(J, e, c);
  ASSERT_GT(std::max(scaled.head<3>().norm() / P, scaled.tail<3>().norm() / R), 10.0);  // guard: limits bind
  scaled /= std::max(scaled.head<3>().norm() / P, scaled.tail<3>().norm() / R) / reach;
  EXPECT_LT((e + J * x).norm(), (e + J * scaled).norm());
  // Limits that do not bind: the plain damped step.
  EXPECT_LT((bounded_least_squares(J, e, c, 1e3, 1e3) - damped_least_squares(J, e, c)).norm(), 1e-9);
}

TEST(BoundedLeastSquares, HoldsTheRollAxis) {
  std::srand(7);  // Eigen's Random draws from std::rand: the same matrices whatever ran before
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(8, 6);
  const Eigen::VectorXd e = Eigen::VectorXd::Random(8);
  InverseSolveConfig c;
  const Vec3 axis = Vec3(1, 2, -1).normalized();
  const Vec6 free = bounded_least_squares(J, e, c, 1e3, 1e3);
  const Vec6 held = bounded_least_squares(J, e, c, 1e3, 1e3, axis);
  ASSERT_GT(std::abs(free.tail<3>().dot(axis)), 1e-3);  // guard: J turns about the axis when free
  EXPECT_LT(std::abs(held.tail<3>().dot(axis)), 1e-2 * std::abs(free.tail<3>().dot(axis)));
}

TEST(DampedLeastSquares, SolvesExactlyWithoutDampingAndShrinksWithIt) {
  std::srand(7);  // Eigen's Random draws from std::rand: the same matrices whatever ran before
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(8, 6);
  const Vec6 x_true = (Vec6() << 1, -2, 3, 0.1, 0.2, -0.3).finished();
  const Eigen::VectorXd e = -J * x_true;
  InverseSolveConfig c;
  c.damping = 0.0;
  EXPECT_LT((damped_least_squares(J, e, c) - x_true).norm(), 1e-10);
  c.damping = 10.0;
  const Vec6 damped = damped_least_squares(J, e, c);
  EXPECT_LT(damped.norm(), 0.5 * x_true.norm());
  EXPECT_GT(damped.norm(), 0.0);
}

}  // namespace
}  // namespace needlesteer::control
