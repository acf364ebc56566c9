#include "control/obj_constraint_controller.hpp"

#include <gtest/gtest.h>


#include "control/jacobian_fd.hpp"
#include "control/jacobian_test_probes.hpp"
#include "core/error.hpp"

namespace needlesteer {
namespace {

using test::setup_with;

TEST(ObjConstraint, LinearizedRowsMatchTheRealStep) {
  test::PreparedGelStep gel;
  ASSERT_TRUE(gel.state.punctured);
  ASSERT_GE(gel.state.shaft_points.size(), 2u);
  const ObjectiveWeights w;
  ObjConstraintController c(ObjConstraintConfig{}, w, setup_with(1.0, 10.0));
  c.command(gel.context(w));
  // At u = 0 the tip-error rows are the finished step's (same law as the PGS found).
  const Objectives held = gel.evaluate(gel.base);
  ASSERT_GT(held.e_p.norm(), 1e-3);  // guard
  EXPECT_LT((c.rows_value().head<3>() - w.position * held.e_p).norm(), 1e-3 * held.e_p.norm());
  EXPECT_NEAR(c.rows_value().tail<3>().norm(), weighted_rcm(held.e_rcm, w).norm(),
              1e-3 * weighted_rcm(held.e_rcm, w).norm() + 1e-9);
  // Their Jacobian matches the finite-difference one of the real step (tip rows).
  const FdJacobian fd = central_difference_jacobian(gel, gel.base, 1e-5, 1e-4, w);
  const Eigen::MatrixXd Jp = c.rows_jacobian().topRows<3>();
  ASSERT_GT(fd.J.topRows<3>().norm(), 0.1);
  EXPECT_LT((Jp - fd.J.topRows<3>()).norm(), 0.05 * fd.J.topRows<3>().norm()) << "obj\n" << Jp << "\nfd\n"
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
  EXPECT_LT((c.rows_value().tail<3>() - weighted_rcm(held.e_rcm, w)).norm(), 1e-3 * weighted_rcm(held.e_rcm, w).norm());
  const FdJacobian fd = central_difference_jacobian(gel, gel.base, 1e-5, 1e-4, w);
  const Eigen::MatrixXd Jr = c.rows_jacobian().bottomRows<3>();
  ASSERT_GT(fd.J.bottomRows<3>().norm(), 1e-3);
  EXPECT_LT((Jr - fd.J.bottomRows<3>()).norm(), 0.05 * fd.J.bottomRows<3>().norm()) << "obj\n" << Jr << "\nfd\n"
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
}  // namespace needlesteer
