#pragma once
#include "core/layers.hpp"
// A linear tetrahedral mesh: nodes (m), positively oriented tets, tagged boundary triangles.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/pose.hpp"

namespace needlesteer::mesh {

using Tet = std::array<int, 4>;  // node ids; orientation: signed volume > 0
using Tri = std::array<int, 3>;  // node ids of a boundary triangle (outward normal, right hand)

struct BoundaryFace {
  Tri nodes;
  int tag = 0;  // index into TetMesh::tag_names
};

struct TetMesh {
  std::vector<Vec3> nodes;             // rest positions (m)
  std::vector<Tet> tets;               // positively oriented
  std::vector<BoundaryFace> faces;     // tagged boundary triangles
  std::vector<std::string> tag_names;  // face tag id -> name ("x-", "clamp", ...)

  int num_nodes() const { return static_cast<int>(nodes.size()); }
  int num_tets() const { return static_cast<int>(tets.size()); }

  /// Signed volume of tet e (m^3), from the rest positions.
  double tet_volume(int e) const;
  /// Sum of the tet volumes (m^3).
  double total_volume() const;

  /// Tag id of a face tag name; InputError listing the known names when absent.
  int tag_id(std::string_view name) const;
  /// Sorted, unique ids of the nodes on faces tagged `name` (InputError when the tag is unknown).
  std::vector<int> nodes_with_tag(std::string_view name) const;

  /// Quality check: node ids in range, every tet volume > `min_volume_ratio` * mean volume.
  /// Throws InputError naming `where`, the element index and its volume otherwise.
  void validate(std::string_view where, double min_volume_ratio = 1e-8) const;
};

/// Boundary triangles of a tet set (faces belonging to exactly one tet), oriented with the
/// outward normal, in a deterministic order (by owning tet, then local face).
std::vector<Tri> boundary_triangles(const std::vector<Tet>& tets);

/// Signed volume of the tet (a, b, c, d): ((b-a) x (c-a)) . (d-a) / 6 (m^3).
double signed_tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace needlesteer::mesh
