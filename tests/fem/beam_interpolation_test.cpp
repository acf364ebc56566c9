// Centreline interpolation, its Jacobian and the projection of points onto the needle.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "fem/beam_interpolation.hpp"
#include "fem/beam_model.hpp"
#include "fem/beam_static.hpp"

namespace needlesteer::fem {
namespace {

struct Bent {
  BeamModel model{NeedleConfig{}};
  Pose base{Vec3(0.05, 0.0, -0.02), so3_exp(Vec3(0.1, 0.6, -0.3))};
  BeamState state = make_rest_state(model, base);
  Bent() {
    const double EI = model.bending_stiffness(), L = model.length();
    Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dofs());
    load.segment<3>(model.dofs() - 6) = (3 * EI / (L * L)) * base.R.col(1) + (1 * EI / (L * L)) * base.R.col(2);
    BeamStaticOptions opt;
    opt.load_steps = 4;
    EXPECT_TRUE(solve_static(model, state, load, opt).converged);
  }
};

TEST(BeamInterpolation, RestBeamIsTheBaseAxis) {
  const BeamModel m{NeedleConfig{}};
  const Pose base{Vec3(1, 2, 3), so3_exp(Vec3(0.3, -0.2, 1.0))};
  const BeamState s = make_rest_state(m, base);
  for (double sa : {0.0, 0.031, 0.075, 0.15}) {
    const BeamPoint p = beam_point(m, s, sa);
    EXPECT_LT((p.position - base.apply(Vec3(sa, 0, 0))).norm(), 1e-14);
    EXPECT_LT((p.tangent - base.R.col(0)).norm(), 1e-13);
  }
}

TEST(BeamInterpolation, PassesThroughNodesAndIsContinuous) {
  const Bent b;
  const BeamModel& m = b.model;
  ASSERT_GT((b.state.tip() - b.base.apply(Vec3(m.length(), 0, 0))).norm(), 0.02);  // really bent
  for (int i = 0; i < m.nodes(); ++i)
    EXPECT_LT((beam_point(m, b.state, m.abscissa(i)).position - b.state.x[i]).norm(), 1e-14);
  for (int i = 1; i + 1 < m.nodes(); ++i) {
    const double s = m.abscissa(i), eps = 1e-9;
    const BeamPoint lo = beam_point(m, b.state, s - eps), hi = beam_point(m, b.state, s + eps);
    EXPECT_NE(lo.element, hi.element);
    EXPECT_LT((lo.position - hi.position).norm(), 1e-8);
    EXPECT_LT((lo.tangent - hi.tangent).norm(), 1e-3);  // C1 up to the discretization
  }
  EXPECT_LT((beam_point(m, b.state, m.length()).tangent - b.state.tip_direction()).norm(), 1e-3);
}

TEST(BeamInterpolation, FreeJacobianDropsTheBaseAndMatchesFiniteDifferences) {
  const Bent b;
  const BeamModel& m = b.model;
  for (double s : {0.2 * m.element_length(), 0.61 * m.length(), m.length()}) {
    const Eigen::MatrixXd H = beam_point_jacobian_free(m, b.state, s);
    ASSERT_GT(H.norm(), 0.1);
    for (int j = 0; j < m.free_dofs(); ++j) {
      const double h = (j % 6) < 3 ? 1e-8 : 1e-6;
      BeamState p = b.state, q = b.state;
      Eigen::VectorXd d = Eigen::VectorXd::Zero(m.dofs());
      d(6 + j) = h;
      apply_displacement(m, p, d);
      apply_displacement(m, q, -d);
      const Vec3 fd = (beam_point(m, p, s).position - beam_point(m, q, s).position) / (2 * h);
      EXPECT_LT((H.col(j) - fd).norm(), 1e-6) << "s " << s << " dof " << j;
    }
  }
}

TEST(BeamInterpolation, ProjectionRecoversTheAbscissa) {
  const Bent b;
  const BeamModel& m = b.model;
  // Points offset from the centreline along a normal, inside elements and at an element end.
  // At a node the tangent is only continuous up to the discretization (~1e-4 rad here), so the
  // normal of one side is off by that much and the closest point moves by offset x jump.
  for (auto [s, tol] : {std::pair{0.013, 1e-9}, {0.0625, 1e-6}, {0.075, 1e-6}, {0.1374, 1e-9}}) {
    const BeamPoint p = beam_point(m, b.state, s);
    const Vec3 normal = p.tangent.unitOrthogonal();
    EXPECT_NEAR(project_onto_beam(m, b.state, p.position + 1e-3 * normal), s, tol) << s;
  }
  // Beyond the tip and behind the base the closest point is the end.
  EXPECT_DOUBLE_EQ(project_onto_beam(m, b.state, b.state.tip() + 0.01 * b.state.tip_direction()), m.length());
  EXPECT_DOUBLE_EQ(project_onto_beam(m, b.state, b.base.p - 0.01 * b.base.R.col(0)), 0.0);
}

}  // namespace
}  // namespace needlesteer::fem
