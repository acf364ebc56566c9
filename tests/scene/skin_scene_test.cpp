// tissue.skin: the skin slab as a second body in front of the entry face, the entry point on its
// outer face, trajectories through the gap into the tissue, and the configuration errors.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "scene/embedded_trajectory.hpp"
#include "scene/skin_layer.hpp"
#include "scene/target_sampler.hpp"
#include "scene/tissue_scene.hpp"

namespace needlesteer::scene {
namespace {

// The default 12 x 8 x 8 cm gel (entry face x = 0, clamped at y-), coarser, with a 6 mm skin.
TissueConfig with_skin(const std::string& clamp = "rim") {
  TissueConfig t;
  t.mesh.cells_x = 6;
  t.skin.thickness = 0.006;
  t.skin.gap = 0.005;
  t.skin.cells = 2;
  t.skin.clamp = clamp;
  return t;
}

TEST(SkinScene, SkinIsASecondBodyInFrontOfTheEntryFaceWithItsOwnMaterial) {
  const TissueConfig t = with_skin();
  const TissueScene scene(t, NeedleStartConfig{});
  const TissueModel& m = scene.tissue();
  ASSERT_EQ(m.num_bodies(), 2);
  EXPECT_EQ(m.material(1).young_modulus, 20e3);
  EXPECT_EQ(m.material(1).poisson_ratio, 0.3);
  EXPECT_EQ(m.material(0).young_modulus, t.material.young_modulus);
  // Skin nodes: x in [-11, -5] mm, the gel's lateral extent; 2 x 4 x 4 cells.
  int skin_nodes = 0;
  for (int i = m.first_node(1); i < m.first_node(2); ++i) {
    const Vec3& p = m.mesh().nodes[i];
    EXPECT_GE(p.x(), -0.011 - 1e-12);
    EXPECT_LE(p.x(), -0.005 + 1e-12);
    EXPECT_LE(std::abs(p.y()), 0.04 + 1e-12);
    ++skin_nodes;
  }
  EXPECT_EQ(skin_nodes, 3 * 5 * 5);
  EXPECT_EQ(m.first_tet(2) - m.first_tet(1), 6 * 2 * 4 * 4);
  // Entry point: the centre of the skin's outer face.
  EXPECT_NEAR((scene.entry_point() - Vec3(-0.011, 0, 0)).norm(), 0.0, 1e-12);
  ASSERT_NE(scene.target_body_locator(), nullptr);
  EXPECT_TRUE(scene.rest_locator().locate(Vec3(-0.008, 0.01, 0)).has_value());  // in the skin
  EXPECT_FALSE(scene.rest_locator().locate(Vec3(-0.002, 0.0, 0)).has_value());  // the gap
  EXPECT_FALSE(scene.target_body_locator()->locate(Vec3(-0.008, 0.01, 0)).has_value());
}

TEST(SkinScene, RimClampHoldsTheSkinAtItsEdgesTissueClampOnTheTissuesFace) {
  for (const std::string clamp : {"rim", "tissue"}) {
    SCOPED_TRACE(clamp);
    const TissueScene scene(with_skin(clamp), NeedleStartConfig{});
    const TissueModel& m = scene.tissue();
    int skin_fixed = 0;
    for (int i : m.fixed_nodes()) {
      if (m.body_of_node(i) != 1) continue;
      ++skin_fixed;
      const Vec3& p = m.mesh().nodes[i];
      const bool on_rim = std::abs(std::abs(p.y()) - 0.04) < 1e-12 || std::abs(std::abs(p.z()) - 0.04) < 1e-12;
      if (clamp == "rim") EXPECT_TRUE(on_rim);
      else EXPECT_NEAR(p.y(), -0.04, 1e-12);  // the gel's clamp face y-
    }
    EXPECT_EQ(skin_fixed, clamp == "rim" ? 3 * 16 : 3 * 5);
  }
}

TEST(SkinScene, SkinOnAnotherBoxFace) {
  TissueConfig t = with_skin();
  NeedleStartConfig start;
  start.entry_face = "y+";
  start.direction = Vec3(0, -1, 0);
  const TissueScene scene(t, start);
  EXPECT_NEAR((scene.entry_point() - Vec3(0.06, 0.04 + 0.005 + 0.006, 0)).norm(), 0.0, 1e-12);
}

TEST(SkinScene, ConfigurationErrorsNameTheKey) {
  auto error = [](const TissueConfig& t, const NeedleStartConfig& s) {
    try {
      TissueScene scene(t, s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TissueConfig gmsh = with_skin();
  gmsh.mesh.source = "gmsh";
  gmsh.mesh.file = "liver.msh";
  EXPECT_NE(error(gmsh, {}).find("tissue.skin.thickness"), std::string::npos) << error(gmsh, {});
  NeedleStartConfig by_point;
  by_point.entry_face = "";
  EXPECT_NE(error(with_skin(), by_point).find("start.entry_face"), std::string::npos);
  TissueConfig bad_clamp = with_skin();
  bad_clamp.skin.clamp = "edges";
  EXPECT_NE(error(bad_clamp, {}).find("tissue.skin.clamp"), std::string::npos);
}

TEST(SkinScene, TrajectoriesCrossTheGapAndStayInTheTissueFromItsSurfaceOn) {
  const TissueScene scene(with_skin(), NeedleStartConfig{});
  TrajectoryConfig traj;
  TargetConfig targets;
  for (int i = 0; i < 20; ++i) {
    Rng rng = trajectory_rng(99 + static_cast<unsigned>(i), i);
    const PathShape p = sample_trajectory(traj, targets, scene, rng);
    EXPECT_NEAR((p.entry() - scene.entry_point()).norm(), 0.0, 1e-15);
    EXPECT_TRUE(scene.target_body_locator()->locate(p.end()).has_value());
    bool in_gel = false, crossed_gap = false;
    for (int k = 1; k <= 100; ++k) {
      const Vec3 q = p.point(p.length() * k / 100);
      const bool inside = scene.target_body_locator()->locate(q).has_value();
      EXPECT_FALSE(in_gel && !inside) << "left the gel at " << q.transpose();
      in_gel = in_gel || inside;
      crossed_gap = crossed_gap || !scene.rest_locator().locate(q).has_value();
    }
    EXPECT_TRUE(crossed_gap);
  }
}

TEST(SkinScene, EmbeddedTrajectoryCarriesTheGapBetweenTheBodies) {
  const TissueScene scene(with_skin(), NeedleStartConfig{});
  const PathShape path = PathShape::straight(scene.entry_point(), Vec3(1, 0.1, 0).normalized(), 0.05);
  const EmbeddedTrajectory traj(path, scene.mesh(), scene.rest_locator());
  const Eigen::VectorXd& X0 = scene.tissue().rest_positions();
  for (double s = 0.0; s <= 0.05; s += 0.0005) EXPECT_LT((traj.point(s, X0) - path.point(s)).norm(), 1e-12) << s;
  // Both bodies moved rigidly: the path, in the gap too, moves alike.
  Eigen::VectorXd x = X0;
  const Vec3 d(0.001, -0.002, 0.003);
  for (Eigen::Index i = 0; i < x.size() / 3; ++i) x.segment<3>(3 * i) += d;
  for (double s = 0.0; s <= 0.05; s += 0.0005) EXPECT_LT((traj.point(s, x) - path.point(s) - d).norm(), 1e-12) << s;
  // Only the skin moved: a gap point between its inner face (6 mm along the path) and the gel
  // (11 mm) moves by the interpolated share.
  x = X0;
  for (int i = scene.tissue().first_node(1); i < scene.tissue().first_node(2); ++i) x.segment<3>(3 * i) += d;
  const double s_skin = 0.006 / path.tangent(0).x(), s_gel = 0.011 / path.tangent(0).x(), s = 0.5 * (s_skin + s_gel);
  const Vec3 moved = traj.point(s, x) - path.point(s);
  EXPECT_GT(moved.norm(), 0.2 * d.norm());
  EXPECT_LT(moved.norm(), 0.8 * d.norm());
}

TEST(SkinScene, NoSkinIsOneBody) {
  TissueConfig t = with_skin();
  t.skin.thickness = 0.0;
  const TissueScene scene(t, NeedleStartConfig{});
  EXPECT_EQ(scene.tissue().num_bodies(), 1);
  EXPECT_EQ(scene.target_body_locator(), nullptr);
  EXPECT_NEAR(scene.entry_point().norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace needlesteer::scene
