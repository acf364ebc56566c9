#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "core/rng.hpp"
#include "mesh/box_mesh.hpp"
#include "mesh/tet_locator.hpp"

namespace needlesteer::mesh {
namespace {

TEST(TetLocator, FindsContainingTetAndReproducesThePoint) {
  const TetMesh mesh = make_box_mesh(MeshConfig{});
  const TetLocator locator(mesh);
  const Eigen::VectorXd x = flatten_positions(mesh.nodes);
  Rng rng = Rng::for_trial(1, 2, 3);
  const MeshConfig c;
  for (int k = 0; k < 200; ++k) {
    const Vec3 p = c.origin + Vec3(rng.uniform(), rng.uniform(), rng.uniform()).cwiseProduct(c.size);
    const auto loc = locator.locate(p);
    ASSERT_TRUE(loc.has_value()) << k;
    EXPECT_GE(loc->bary.minCoeff(), -1e-10);
    EXPECT_NEAR(loc->bary.sum(), 1.0, 1e-12);
    EXPECT_LT((loc->point(mesh.tets, x) - p).norm(), 1e-14);
  }
}

TEST(TetLocator, OutsidePointsAndNearest) {
  const TetMesh mesh = make_box_mesh(MeshConfig{});
  const TetLocator locator(mesh);
  const Vec3 outside(-0.01, 0.0, 0.0);  // 1 cm before the entry face x = 0
  EXPECT_FALSE(locator.locate(outside).has_value());
  const TetLocation near = locator.locate_nearest(outside);
  ASSERT_GE(near.tet, 0);
  EXPECT_LT((near.point(mesh.tets, flatten_positions(mesh.nodes)) - Vec3(0, 0, 0)).norm(), 1e-12);
}

TEST(TetLocator, LocatesInDeformedConfiguration) {
  const TetMesh mesh = make_box_mesh(MeshConfig{});
  Eigen::VectorXd x = flatten_positions(mesh.nodes);
  for (int i = 0; i < mesh.num_nodes(); ++i) x[3 * i + 1] += 0.02 + 0.1 * x[3 * i];  // shear + shift in y
  const TetLocator deformed(mesh, x);
  const Vec3 p(0.06, 0.02 + 0.006 + 0.01, 0.0);
  const auto loc = deformed.locate(p);
  ASSERT_TRUE(loc.has_value());
  EXPECT_LT((loc->point(mesh.tets, x) - p).norm(), 1e-14);
  // Its material point: the same barycentric weights in the rest mesh, y shifted back.
  const Vec3 rest = loc->point(mesh.tets, flatten_positions(mesh.nodes));
  EXPECT_NEAR(rest.y(), 0.01, 1e-12);
}

}  // namespace
}  // namespace needlesteer::mesh
