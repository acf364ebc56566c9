#include "control/jacobian_fd.hpp"
#include "core/layers.hpp"

#include <gtest/gtest.h>

#include "control/jacobian_test_probes.hpp"

namespace needlesteer::control {
namespace {

/// Forward differences (one-sided) with the same steps, for comparison.
Mat86 forward_difference(const ObjectiveProbe& probe, const Pose& x, double dt, double dr, const ObjectiveWeights& w) {
  const Vec8 e0 = weighted_objectives(probe.evaluate(x), w);
  Mat86 J;
  for (int i = 0; i < 6; ++i) {
    const double h = i < 3 ? dt : dr;
    J.col(i) = (weighted_objectives(probe.evaluate(x.moved_by(axis_increment(i, h))), w) - e0) / h;
  }
  return J;
}

// The real step against itself: no independent derivative of the whole step here (the
// obj-constraint linearization is one, and matches these central differences to 4e-12 on the
// tip rows: obj_constraint_test.cpp; the FD code itself meets the closed form on a rigid needle
// below). What this checks is that the central differences at the iso controller's operating
// steps have converged, so they are the derivative and not a secant across a kink.
TEST(JacobianFd, CentralMatchesOneSidedOnThePreparedGelStep) {
  test::PreparedGelStep gel;
  ASSERT_TRUE(gel.state.punctured);
  ASSERT_GE(gel.state.shaft_points.size(), 2u);  // a shaft point beyond the entry: real coupling
  const ObjectiveWeights w;
  const double dt = 1e-5, dr = 1e-4;
  const FdJacobian c = central_difference_jacobian(gel, gel.base, dt, dr, w);
  const Mat86 f = forward_difference(gel, gel.base, dt, dr, w);
  // Guard: the tip follows a lateral base translation partly (the tissue holds the shaft), and
  // the objectives depend on every EEF axis.
  EXPECT_GT((c.J.block<3, 3>(0, 0).norm()), 0.1);
  for (int i : {0, 1, 2, 4, 5}) EXPECT_GT(c.J.col(i).norm(), 1e-4) << "column " << i;  // (3: twist about the axis)
  // The one-sided difference is off by its first-order truncation h/2 E'' (measured 7.9e-4 of
  // |J|, proportional to the steps: 3.2e-3 at 4x, 8.0e-5 at 0.1x), so it can only be compared that
  // far: 8e-3. A wrong scale of the central differences fails it (their / 2h x 1.01: 1.0e-2).
  EXPECT_LT((c.J - f).norm(), 8e-3 * c.J.norm()) << "central\n" << c.J << "\nforward\n" << f;
  // Halving the steps moves the central difference by its second-order truncation only: 1.6e-6
  // of |J| measured (4x smaller per halving: the shaft slides, the step is smooth here; a kink
  // between the probes leaves a first-order change: about the base held one step back, where
  // the axial probes straddle the shaft friction's stick-slip, it reads 8.4e-5). 2e-5 allowed.
  const FdJacobian half = central_difference_jacobian(gel, gel.base, dt / 2, dr / 2, w);
  EXPECT_LT((c.J - half.J).norm(), 2e-5 * c.J.norm()) << "h\n" << c.J << "\nh/2\n" << half.J;
  // The centre estimates E at the unperturbed pose to second order in the steps: 4.0e-7
  // measured, 4e-6 allowed.
  const Vec8 e0 = weighted_objectives(gel.evaluate(gel.base), w);
  EXPECT_LT((c.center - e0).norm(), 4e-6 * e0.norm());
}

// Held probes (ProbeSet::kHeld): where the shaft slides on both sides of every probe the held set
// is the one each probe's solve finds, so J is the solved one (to the GS tolerance's noise), and
// the centre is E evaluated at the pose itself.
TEST(JacobianFd, HeldProbesMatchSolvedOnesWhereTheShaftSlides) {
  test::PreparedGelStep gel;
  const ObjectiveWeights w;
  const FdJacobian solved = central_difference_jacobian(gel, gel.base, 1e-4, 1e-3, w, ProbeSet::kSolved);
  const FdJacobian held = central_difference_jacobian(gel, gel.base, 1e-4, 1e-3, w, ProbeSet::kHeld);
  ASSERT_GT(held.J.norm(), 0.5);  // guard: the tip follows the base
  EXPECT_LT((held.J - solved.J).norm(), 1e-9 * solved.J.norm()) << "held\n" << held.J << "\nsolved\n" << solved.J;
  const Vec8 e0 = weighted_objectives(gel.evaluate(gel.base), w);
  EXPECT_EQ(held.center, e0);
  EXPECT_GT((solved.center - e0).norm(), 0.0);  // guard: the solved centre is the mean of the 12
}

TEST(JacobianFd, RigidNeedleMatchesTheAnalyticDerivative) {
  test::RigidNeedleProbe rigid;
  rigid.ref.target = Vec3(0.12, 0.01, 0.0);
  rigid.ref.target_tangent = Vec3(1, 0.2, 0.1);
  rigid.ref.entry_point = Vec3(0.05, 0.003, -0.002);
  const Pose x{Vec3(0.0, 0.001, 0.0), so3_exp(Vec3(0.0, 0.05, 0.1))};
  const FdJacobian c = central_difference_jacobian(rigid, x, 1e-5, 1e-5, ObjectiveWeights{});
  // e_p = target - p - L R e_x: -I in translation, [L axis]x in rotation (world increments).
  EXPECT_LT((c.J.block<3, 3>(0, 0) + Mat3::Identity()).norm(), 1e-8);
  EXPECT_LT((c.J.block<3, 3>(0, 3) - skew(rigid.length * x.R.col(0))).norm(), 1e-8);
}

TEST(JacobianFd, WeightsScaleTheRows) {
  test::RigidNeedleProbe rigid;
  rigid.ref.target = Vec3(0.12, 0.01, 0.0);
  rigid.ref.target_tangent = Vec3(1, 0.2, 0.1);
  rigid.ref.entry_point = Vec3(0.05, 0.003, -0.002);
  const Pose x{Vec3::Zero(), so3_exp(Vec3(0.0, 0.05, 0.1))};
  ObjectiveWeights w;
  const FdJacobian a = central_difference_jacobian(rigid, x, 1e-5, 1e-5, w);
  w.position *= 2.0;
  w.theta1 = 0.0;
  const FdJacobian b = central_difference_jacobian(rigid, x, 1e-5, 1e-5, w);
  ASSERT_GT(a.J.row(3).norm(), 1e-4);  // guard: theta_1 depends on the pose
  EXPECT_LT((b.J.topRows<3>() - 2.0 * a.J.topRows<3>()).norm(), 1e-12);
  EXPECT_EQ(b.J.row(3).norm(), 0.0);
  EXPECT_LT((b.J.bottomRows<4>() - a.J.bottomRows<4>()).norm(), 1e-12);
}

}  // namespace
}  // namespace needlesteer::control
