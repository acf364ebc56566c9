#include "control/obj_constraint_controller.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include "control/jacobian_fd.hpp"
#include "control/jacobian_test_probes.hpp"
#include "core/error.hpp"

namespace needlesteer::control {
namespace {

using test::setup_with;

TEST(ObjConstraint, LinearizedRowsMatchTheRealStep) {
  test::PreparedGelStep gel;
  ASSERT_TRUE(gel.state.punctured);
  ASSERT_GE(gel.state.shaft_points.size(), 2u);
  const ObjectiveWeights w;
  ObjConstraintController c(ObjConstraintConfig{}, w, setup_with(1.0, 10.0));
  c.command(gel.context(w));
  // At u = 0 the tip-error rows are the finished step's (same law as the PGS found): 1.7e-16
  // and 4.3e-16 measured, round-off; 1e-12 allowed.
  const Objectives held = gel.evaluate(gel.base);
  ASSERT_GT(held.e_p.norm(), 1e-3);  // guard
  EXPECT_LT((c.rows_value().head<3>() - w.position * held.e_p).norm(), 1e-12 * held.e_p.norm());
  EXPECT_NEAR(c.rows_value().tail<3>().norm(), weighted_rcm(held.e_rcm, w).norm(),
              1e-12 * weighted_rcm(held.e_rcm, w).norm());
  // Their Jacobian (the linearized constraint problem, an analytic derivative) matches the
  // central differences of the real step (tip rows). While the shaft slides the PGS keeps its
  // law, so the step is affine in the base increment and the two agree to round-off: 3.8e-12
  // measured, the same from 0.1x to 4x the steps; 1e-10 allowed (the compliance W_aa of the
  // frozen rows x 1.01 fails it).
  const FdJacobian fd = central_difference_jacobian(gel, gel.base, 1e-5, 1e-4, w);
  const Eigen::MatrixXd Jp = c.rows_jacobian().topRows<3>();
  ASSERT_GT(fd.J.topRows<3>().norm(), 0.1);
  EXPECT_LT((Jp - fd.J.topRows<3>()).norm(), 1e-10 * fd.J.topRows<3>().norm()) << "obj\n"
                                                                               << Jp << "\nfd\n"
                                                                               << fd.J.topRows<3>();
}

TEST(ObjConstraint, RcmRowsFollowTheGrowingWeight) {
  // A radius well below the fixture's entry push, so the weight's growth dominates the rows.
  test::PreparedGelStep gel;
  ObjectiveWeights w;
  const Objectives held = gel.evaluate(gel.base);
  ASSERT_GT(held.e_rcm.norm(), 1e-6) << "guard: the fixture pushes the entry point";
  w.rcm_radius = 0.3 * held.e_rcm.norm();
  ObjConstraintController c(ObjConstraintConfig{}, w, setup_with(1.0, 10.0));
  c.command(gel.context(w));
  // 1.9e-15 measured; 1e-12 allowed.
  EXPECT_LT((c.rows_value().tail<3>() - weighted_rcm(held.e_rcm, w)).norm(),
            1e-12 * weighted_rcm(held.e_rcm, w).norm());
  // The floor here is the controller's linearization, not the differences (the same from 0.1x
  // to 4x the steps): the rows take the closest shaft point, the shaft tangent and the weight's
  // derivative at the step's start, while the finished step has advanced the needle, and keep
  // only the closest point's motion normal to the shaft (dropping e_rcm . d(tangent): with the
  // default radius the differences' axial entry is 6.9e-4 of |J| 0.12, the rows' 0). Measured
  // 5.2e-3 here (7.0e-3 with the default radius), the rows 0.4% below the differences; 1e-2
  // allowed. So a 2% error either way fails (the weight's derivative D x 1.02: 1.6e-2, x 0.98:
  // 2.4e-2), and a 1% one that adds to the deficit (the differences' / 2h x 0.99: 1.44e-2); a
  // 1% one that cancels it (/ 2h x 1.01: 6.8e-3) passes.
  const FdJacobian fd = central_difference_jacobian(gel, gel.base, 1e-5, 1e-4, w);
  const Eigen::MatrixXd Jr = c.rows_jacobian().bottomRows<3>();
  ASSERT_GT(fd.J.bottomRows<3>().norm(), 1e-3);
  EXPECT_LT((Jr - fd.J.bottomRows<3>()).norm(), 1e-2 * fd.J.bottomRows<3>().norm()) << "obj\n"
                                                                                    << Jr << "\nfd\n"
                                                                                    << fd.J.bottomRows<3>();
}

TEST(ObjConstraint, AStepReducesTheObjectiveOnTheGel) {
  test::PreparedGelStep gel;
  const ObjectiveWeights w;
  ControllerConfig cfg;
  cfg.kind = "obj-constraint";
  auto c = make_controller(cfg, setup_with(1.0, 10.0));
  EXPECT_EQ(c->name(), "obj-constraint");
  const Vec6 d = c->command(gel.context(w));
  const double held = weighted_objectives(gel.evaluate(gel.base), w).norm();
  const double moved = weighted_objectives(gel.evaluate(gel.base.moved_by(d)), w).norm();
  ASSERT_GT(held, 1e-3);
  EXPECT_LT(moved, 0.8 * held) << "held " << held << " moved " << moved << " d " << d.transpose();
}

TEST(ObjConstraint, SpeedLimitsAreApplied) {
  test::PreparedGelStep gel;
  const ObjectiveWeights w;
  ObjConstraintController c(ObjConstraintConfig{}, w, setup_with(5e-3, 0.2));
  const Vec6 d = c.command(gel.context(w));
  // The target is 5 mm away: the trust region reaches the tighter limit (bisection: 1e-3).
  EXPECT_LE(d.head<3>().norm(), 5e-3 * 0.02 * (1 + 1e-12));
  EXPECT_LE(d.tail<3>().norm(), 0.2 * 0.02 * (1 + 1e-12));
  EXPECT_NEAR(test::reach(d, setup_with(5e-3, 0.2)), 1.0, 2e-3);
}

TEST(ObjConstraint, NeedsThePreparedSimulator) {
  ObjConstraintController c(ObjConstraintConfig{}, ObjectiveWeights{}, setup_with(5e-3, 0.2));
  EXPECT_THROW(c.command(ControlContext{}), NumericalError);
}

}  // namespace
}  // namespace needlesteer::control
