#include "scene/skin_layer.hpp"
#include "core/layers.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::scene {

namespace {

int box_face(const std::string& name) {
  const int f = box_face_index(name);
  if (f >= 0) return f;
  throw InputError("start.entry_face",
                   "a skin layer (tissue.skin.thickness > 0) lies in front of the entry face: "
                   "it must be a box face (x-, x+, y-, y+, z-, z+), not '" +
                       name + "'");
}

}  // namespace

MeshConfig skin_box(const MeshConfig& tissue, const SkinConfig& skin, const std::string& entry_face) {
  if (tissue.source != "box")
    throw InputError("tissue.skin.thickness",
                     "a skin layer is generated in front of a box mesh's entry face: it needs tissue.mesh.source box "
                     "(a Gmsh tissue mesh: set tissue.skin.thickness to 0)");
  const int face = box_face(entry_face);
  const int axis = face / 2;
  const bool low_side = face % 2 == 0;
  MeshConfig box = tissue;
  box.size[axis] = skin.thickness;
  box.origin[axis] =
      low_side ? tissue.origin[axis] - skin.gap - skin.thickness : tissue.origin[axis] + tissue.size[axis] + skin.gap;
  (axis == 0 ? box.cells_x : axis == 1 ? box.cells_y : box.cells_z) = skin.cells;
  return box;
}

std::vector<int> skin_clamped_nodes(const TetMesh& skin_mesh, const SkinConfig& skin, const std::string& entry_face,
                                    const std::string& tissue_clamp) {
  if (skin.clamp == "tissue") return skin_mesh.nodes_with_tag(tissue_clamp);
  if (skin.clamp != "rim")
    throw InputError("tissue.skin.clamp", "unknown '" + skin.clamp + "' (expected rim or tissue)");
  const int axis = box_face(entry_face) / 2;
  std::vector<int> ids;
  for (int f = 0; f < 6; ++f) {
    if (f / 2 == axis) continue;
    const std::vector<int> side = skin_mesh.nodes_with_tag(kBoxFaceTags[static_cast<std::size_t>(f)]);
    ids.insert(ids.end(), side.begin(), side.end());
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace needlesteer::scene
