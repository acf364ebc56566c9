#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <set>
#include <vector>

#include "core/error.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::mesh {
namespace {

MeshConfig small_box() {
  return {.size = {0.03, 0.02, 0.04}, .origin = {0.01, -0.01, 0.0}, .cells_x = 3, .cells_y = 2, .cells_z = 4};
}

// What validate() says of `mesh`, read from `where`: the InputError's message, "" when it passes.
std::string validation_error(const TetMesh& mesh, const std::string& where) {
  try {
    mesh.validate(where);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BoxMesh, DefaultConfigHas960Tets) {
  const TetMesh mesh = make_box_mesh(MeshConfig{});
  EXPECT_EQ(mesh.num_tets(), 960);
  EXPECT_EQ(mesh.num_nodes(), 11 * 5 * 5);
}

/// The tets as sorted node-position tuples after mapping every node through `map`.
std::set<std::vector<long>> tet_set(const TetMesh& mesh, const std::function<Vec3(const Vec3&)>& map) {
  std::set<std::vector<long>> out;
  for (const Tet& t : mesh.tets) {
    std::vector<long> key;
    std::vector<std::array<long, 3>> pts;
    for (int k = 0; k < 4; ++k) {
      const Vec3 p = map(mesh.nodes[static_cast<size_t>(t[k])]) * 1e6;  // um grid
      pts.push_back({std::lround(p.x()), std::lround(p.y()), std::lround(p.z())});
    }
    std::sort(pts.begin(), pts.end());
    for (const auto& p : pts) key.insert(key.end(), p.begin(), p.end());
    out.insert(key);
  }
  return out;
}

TEST(BoxMesh, MirroredSplitIsSymmetricAboutTheMidPlanesKuhnIsNot) {
  MeshConfig c;  // 10 x 4 x 4 cells, centred on y = z = 0
  auto mirror_y = [](const Vec3& p) { return Vec3(p.x(), -p.y(), p.z()); };
  auto mirror_z = [](const Vec3& p) { return Vec3(p.x(), p.y(), -p.z()); };
  auto same = [](const Vec3& p) { return p; };
  c.split = "mirrored";
  TetMesh mesh = make_box_mesh(c);
  EXPECT_EQ(tet_set(mesh, mirror_y), tet_set(mesh, same));
  EXPECT_EQ(tet_set(mesh, mirror_z), tet_set(mesh, same));
  EXPECT_NEAR(mesh.total_volume(), c.size.prod(), 1e-15);  // conforming cells fill the box
  c.split = "kuhn";
  mesh = make_box_mesh(c);
  EXPECT_NE(tet_set(mesh, mirror_y), tet_set(mesh, same));  // guard: the check can fail
  c.split = "diagonal";
  EXPECT_THROW(make_box_mesh(c), InputError);
}

TEST(BoxMesh, VolumesArePositiveAndSumToTheBox) {
  const MeshConfig c = small_box();
  const TetMesh mesh = make_box_mesh(c);
  for (int e = 0; e < mesh.num_tets(); ++e) ASSERT_GT(mesh.tet_volume(e), 0.0) << "tet " << e;
  EXPECT_NEAR(mesh.total_volume(), c.size.prod(), 1e-15);
}

TEST(BoxMesh, ConformingBoundaryIsTheBoxSurfaceAndTagged) {
  const MeshConfig c = small_box();
  const TetMesh mesh = make_box_mesh(c);
  // A conforming mesh has no internal unshared faces: boundary triangles = 2 per boundary quad.
  const int quads = 2 * (c.cells_x * c.cells_y + c.cells_y * c.cells_z + c.cells_x * c.cells_z);
  EXPECT_EQ(static_cast<int>(boundary_triangles(mesh.tets).size()), 2 * quads);
  ASSERT_EQ(static_cast<int>(mesh.faces.size()), 2 * quads);
  const char* names[] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  const Vec3 lo = c.origin, hi = c.origin + c.size;
  double area_sum = 0;
  for (int t = 0; t < 6; ++t) {
    const int axis = t / 2;
    const double plane = t % 2 ? hi[axis] : lo[axis];
    Vec3 normal = Vec3::Zero();
    normal[axis] = t % 2 ? 1.0 : -1.0;
    for (const BoundaryFace& f : mesh.faces) {
      if (f.tag != mesh.tag_id(names[t])) continue;
      const Vec3 a = mesh.nodes[f.nodes[0]], b = mesh.nodes[f.nodes[1]], d = mesh.nodes[f.nodes[2]];
      for (int id : f.nodes) EXPECT_NEAR(mesh.nodes[id][axis], plane, 1e-12);
      const Vec3 n = (b - a).cross(d - a);
      EXPECT_GT(n.dot(normal), 0.0) << "face of " << names[t] << " not outward";
      area_sum += 0.5 * n.norm();
    }
  }
  const Vec3 s = c.size;
  EXPECT_NEAR(area_sum, 2 * (s.x() * s.y() + s.y() * s.z() + s.x() * s.z()), 1e-12);
  EXPECT_EQ(static_cast<int>(mesh.nodes_with_tag("x-").size()), (c.cells_y + 1) * (c.cells_z + 1));
}

TEST(TetMesh, UnknownTagNamesTheKnownOnes) {
  const TetMesh mesh = make_box_mesh(small_box());
  try {
    mesh.tag_id("clamp");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clamp"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("\"x-\""), std::string::npos);
  }
}

TEST(TetMesh, InvertedAndDegenerateElementsAreNamed) {
  TetMesh mesh = make_box_mesh(small_box());
  std::swap(mesh.tets[7][0], mesh.tets[7][1]);
  const std::string inverted = validation_error(mesh, "test.msh");
  EXPECT_NE(inverted.find("inverted tetrahedron 7"), std::string::npos) << inverted;
  EXPECT_NE(inverted.find("volume -"), std::string::npos) << inverted;
  EXPECT_NE(inverted.find("test.msh"), std::string::npos) << inverted;
  mesh = make_box_mesh(small_box());
  mesh.tets[3][3] = mesh.tets[3][2];  // zero volume
  const std::string degenerate = validation_error(mesh, "m");
  EXPECT_NE(degenerate.find("degenerate tetrahedron 3"), std::string::npos) << degenerate;
}

TEST(BoxMesh, RejectsBadConfig) {
  MeshConfig c = small_box();
  c.cells_y = 0;
  EXPECT_THROW(make_box_mesh(c), InputError);
  c = small_box();
  c.size.z() = -1;
  EXPECT_THROW(make_box_mesh(c), InputError);
}

}  // namespace
}  // namespace needlesteer::mesh
