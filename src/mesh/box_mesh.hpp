#pragma once
#include "core/layers.hpp"
// Structured tetrahedral box (the gel): cells_x * cells_y * cells_z hexahedra, 6 tets each
// (Kuhn split along the main diagonal: conforming across cells, every tet positively oriented),
// boundary triangles tagged "x-", "x+", "y-", "y+", "z-", "z+".
#include <array>
#include <string_view>

#include "mesh/mesh_config.hpp"
#include "mesh/tet_mesh.hpp"

namespace needlesteer::mesh {

/// The box's face tags, in tag-id order: face f lies on axis f / 2, on its low side when f is even.
inline constexpr std::array<std::string_view, 6> kBoxFaceTags{"x-", "x+", "y-", "y+", "z-", "z+"};

/// Index of `name` in kBoxFaceTags, or -1 when it is not a box face.
inline int box_face_index(std::string_view name) {
  for (int f = 0; f < 6; ++f)
    if (kBoxFaceTags[static_cast<std::size_t>(f)] == name) return f;
  return -1;
}

/// Box of `config.size` (m) at `config.origin` (m). InputError on a non-positive size or cell count.
TetMesh make_box_mesh(const MeshConfig& config);

}  // namespace needlesteer::mesh
