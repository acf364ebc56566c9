#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "mesh/box_mesh.hpp"
#include "scene/embedded_trajectory.hpp"
#include "scene/path_shape.hpp"

namespace needlesteer::scene {
namespace {

MeshConfig small_box() {
  MeshConfig m;  // 12 x 8 x 8 cm, entry face x = 0 centred on the x axis
  m.cells_x = 6;
  m.cells_y = 4;
  m.cells_z = 4;
  return m;
}

TEST(PathShape, StraightHasItsLengthAndConstantTangent) {
  const PathShape p = PathShape::straight({0, 0, 0}, {2, 0, 0}, 0.1);
  EXPECT_NEAR((p.end() - p.entry()).norm(), 0.1, 1e-15);
  EXPECT_NEAR((p.tangent(0.05) - Vec3::UnitX()).norm(), 0.0, 1e-15);
}

TEST(PathShape, ArcLengthCurvatureAndTangentMatchTheGeometry) {
  const double kappa = 4.0, L = 0.1;
  const PathShape p = PathShape::arc({0, 0, 0}, {1, 0, 0}, {0.3, 1, 0}, kappa, L);
  // Arc length by fine chords.
  double len = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) len += (p.point(L * (i + 1) / n) - p.point(L * i / n)).norm();
  EXPECT_NEAR(len, L, 1e-9);
  // The curve bends: the chord is shorter than the arc (2 R sin(L kappa / 2)).
  const double chord = (p.end() - p.entry()).norm();
  EXPECT_NEAR(chord, 2.0 / kappa * std::sin(L * kappa / 2.0), 1e-12);
  EXPECT_LT(chord, L - 1e-4);
  // Tangent: unit, the derivative of the point, equal to the entry direction at s = 0.
  EXPECT_NEAR((p.tangent(0.0) - Vec3::UnitX()).norm(), 0.0, 1e-15);
  for (double s : {0.01, 0.05, 0.09}) {
    const double h = 1e-6;
    const Vec3 fd = (p.point(s + h) - p.point(s - h)) / (2 * h);
    EXPECT_NEAR((fd - p.tangent(s)).norm(), 0.0, 1e-8);
    EXPECT_NEAR(p.tangent(s).norm(), 1.0, 1e-14);
  }
  // It stays in the plane spanned by the entry direction and the given normal (z = 0).
  EXPECT_NEAR(p.point(0.07).z(), 0.0, 1e-15);
}

TEST(PathShape, RejectsANormalParallelToTheDirection) {
  EXPECT_THROW(PathShape::arc({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, 3.0, 0.1), InputError);
}

TEST(EmbeddedTrajectory, ReproducesTheRestPathAtRest) {
  const TetMesh mesh = make_box_mesh(small_box());
  const TetLocator locator(mesh);
  const Eigen::VectorXd X = flatten_positions(mesh.nodes);
  const PathShape arc = PathShape::arc({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 3.0, 0.1);
  const EmbeddedTrajectory traj(arc, mesh, locator, 1e-3);
  EXPECT_EQ(traj.sample_count(), 101);
  for (int i = 0; i < traj.sample_count(); ++i) {
    const double s = traj.sample_abscissa(i);
    EXPECT_NEAR((traj.point(s, X) - arc.point(s)).norm(), 0.0, 1e-12) << s;
  }
  // Between samples: chord error of a 1 mm sampling, kappa h^2 / 8 ~ 4e-7 m.
  EXPECT_LT((traj.point(0.0505, X) - arc.point(0.0505)).norm(), 1e-6);
  EXPECT_LT(std::acos(std::min(1.0, traj.tangent(0.0505, X).dot(arc.tangent(0.0505)))), 1e-4);
  EXPECT_NEAR(traj.abscissa_of(arc.point(0.0423), X), 0.0423, 1e-6);
  EXPECT_NEAR(traj.abscissa_of(Vec3(-0.004, 0, 0), X), -0.004, 1e-9);
}

TEST(EmbeddedTrajectory, TangentIsContinuousAcrossSamples) {
  const TetMesh mesh = make_box_mesh(small_box());
  const TetLocator locator(mesh);
  const Eigen::VectorXd X = flatten_positions(mesh.nodes);
  const EmbeddedTrajectory traj(PathShape::arc({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 5.0, 0.1), mesh, locator, 2e-3);
  double worst = 0.0;
  for (int i = 1; i + 1 < traj.sample_count(); ++i) {
    const double s = traj.sample_abscissa(i), e = 1e-9;
    worst = std::max(worst, (traj.tangent(s + e, X) - traj.tangent(s - e, X)).norm());
  }
  EXPECT_LT(worst, 1e-7);
  // Non-trivial: the tangent does turn along the arc (by L kappa = 0.5 rad).
  EXPECT_NEAR(std::acos(traj.tangent(0.0, X).dot(traj.tangent(0.1, X))), 0.5, 5e-3);
}

TEST(EmbeddedTrajectory, MovesWithARigidlyMovedTissue) {
  const TetMesh mesh = make_box_mesh(small_box());
  const TetLocator locator(mesh);
  const Eigen::VectorXd X = flatten_positions(mesh.nodes);
  const EmbeddedTrajectory traj(PathShape::arc({0, 0.001, 0}, {1, 0.1, 0}, {0, 1, 1}, 2.5, 0.1), mesh, locator);
  const Mat3 R = so3_exp(Vec3(0.2, -0.4, 0.7));
  const Vec3 t(0.01, -0.02, 0.03);
  Eigen::VectorXd x(X.size());
  for (int i = 0; i < mesh.num_nodes(); ++i) x.segment<3>(3 * i) = R * X.segment<3>(3 * i) + t;
  for (double s : {0.0, 0.0137, 0.05, 0.0999, 0.1}) {
    EXPECT_NEAR((traj.point(s, x) - (R * traj.point(s, X) + t)).norm(), 0.0, 1e-12) << s;
    EXPECT_NEAR((traj.tangent(s, x) - R * traj.tangent(s, X)).norm(), 0.0, 1e-12) << s;
  }
  EXPECT_GT((traj.point(0.1, x) - traj.point(0.1, X)).norm(), 0.01);  // it did move
}

TEST(VirtualTarget, SlidesAtItsSpeedAndStopsAtTheEnd) {
  EXPECT_DOUBLE_EQ(virtual_target_abscissa(0.0, 2e-3, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(virtual_target_abscissa(10.0, 2e-3, 0.1), 0.02);
  EXPECT_DOUBLE_EQ(virtual_target_abscissa(60.0, 2e-3, 0.1), 0.1);
}

}  // namespace
}  // namespace needlesteer::scene
