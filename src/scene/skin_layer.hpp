#pragma once
#include "core/layers.hpp"
// The skin body of TissueConfig::skin (paper IV.D): a box slab in front of one face of the tissue
// box, the gap between them, the box's lateral extent and cells.
#include <string>
#include <vector>

#include "mesh/mesh_config.hpp"
#include "mesh/tet_mesh.hpp"
#include "scene/scene_config.hpp"

namespace needlesteer::scene {

/// The slab's box mesh settings: in front of the tissue box's face `entry_face` (x-, x+, y-, y+,
/// z-, z+), `skin.gap` away from it, `skin.thickness` thick with `skin.cells` cells across; the
/// slab's face with the same tag is its outer (entry) face. InputError naming tissue.skin.thickness
/// for a Gmsh tissue mesh, start.entry_face for a name that is not a box face.
MeshConfig skin_box(const MeshConfig& tissue, const SkinConfig& skin, const std::string& entry_face);

/// The skin's Dirichlet nodes (ids into `skin_mesh`): skin.clamp rim, its faces along the two axes
/// other than the entry face's; tissue, its faces tagged `tissue_clamp`.
std::vector<int> skin_clamped_nodes(const TetMesh& skin_mesh, const SkinConfig& skin, const std::string& entry_face,
                                    const std::string& tissue_clamp);

}  // namespace needlesteer::scene
