#include "mesh/box_mesh.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <array>

#include "core/error.hpp"

namespace needlesteer::mesh {

TetMesh make_box_mesh(const MeshConfig& config) {
  const int nx = config.cells_x, ny = config.cells_y, nz = config.cells_z;
  if (nx < 1 || ny < 1 || nz < 1) throw InputError("mesh", "box cell counts must be >= 1");
  if (!(config.size.minCoeff() > 0) || !config.size.allFinite())
    throw InputError("mesh.size", "box edge lengths must be positive");
  if (!config.origin.allFinite()) throw InputError("mesh.origin", "box origin must be finite");

  TetMesh mesh;
  auto node = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  mesh.nodes.reserve(static_cast<std::size_t>(nx + 1) * (ny + 1) * (nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        mesh.nodes.push_back(config.origin +
                             Vec3(config.size.x() * i / nx, config.size.y() * j / ny, config.size.z() * k / nz));

  // Kuhn (Freudenthal) split: each tet walks from one corner of its cell to the opposite one
  // along the three axes in one of the 6 orders. Plain: always from the min corner (translation
  // invariant, hence conforming). Mirrored: along every axis with an even cell count, cells in
  // the lower half walk that axis downwards, so the split is the mirror image of the upper half's
  // and the mesh is symmetric about the box's mid-planes. Still conforming: a cell face's
  // diagonal depends only on the walk directions along the face's own two axes, which the two
  // cells sharing the face have in common.
  if (config.split != "kuhn" && config.split != "mirrored")
    throw InputError("mesh.split", "unknown split '" + config.split + "' (expected kuhn or mirrored)");
  const bool mirrored = config.split == "mirrored";
  const std::array<int, 3> counts{nx, ny, nz};
  static constexpr int kOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  mesh.tets.reserve(6 * static_cast<std::size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& order : kOrders) {
          const std::array<int, 3> cell{i, j, k};
          std::array<int, 3> c = cell, step{1, 1, 1};
          for (int a = 0; a < 3; ++a)
            if (mirrored && counts[a] % 2 == 0 && 2 * cell[a] < counts[a]) {
              c[a] = cell[a] + 1;
              step[a] = -1;
            }
          Tet t;
          t[0] = node(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            c[order[s]] += step[order[s]];
            t[s + 1] = node(c[0], c[1], c[2]);
          }
          if (signed_tet_volume(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]], mesh.nodes[t[3]]) < 0)
            std::swap(t[1], t[2]);
          mesh.tets.push_back(t);
        }

  mesh.tag_names.assign(kBoxFaceTags.begin(), kBoxFaceTags.end());
  const Vec3 lo = config.origin, hi = config.origin + config.size;
  for (const Tri& tri : boundary_triangles(mesh.tets)) {
    const Vec3 c = (mesh.nodes[tri[0]] + mesh.nodes[tri[1]] + mesh.nodes[tri[2]]) / 3.0;
    int tag = -1;
    for (int a = 0; a < 3 && tag < 0; ++a) {
      const double tol = 1e-9 * config.size[a];
      if (std::abs(c[a] - lo[a]) < tol) tag = 2 * a;
      else if (std::abs(c[a] - hi[a]) < tol) tag = 2 * a + 1;
    }
    NS_CHECK(tag >= 0, "box boundary triangle off the box faces");
    mesh.faces.push_back({tri, tag});
  }
  std::stable_sort(mesh.faces.begin(), mesh.faces.end(),
                   [](const BoundaryFace& a, const BoundaryFace& b) { return a.tag < b.tag; });
  mesh.validate("box mesh");
  return mesh;
}

}  // namespace needlesteer::mesh
