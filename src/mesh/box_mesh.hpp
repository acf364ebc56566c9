#pragma once
// Structured tetrahedral box (the gel): cells_x * cells_y * cells_z hexahedra, 6 tets each
// (Kuhn split along the main diagonal: conforming across cells, every tet positively oriented),
// boundary triangles tagged "x-", "x+", "y-", "y+", "z-", "z+".
#include "mesh/mesh_config.hpp"
#include "mesh/tet_mesh.hpp"

namespace needlesteer {

/// Box of `config.size` (m) at `config.origin` (m). InputError on a non-positive size or cell count.
TetMesh make_box_mesh(const MeshConfig& config);

}  // namespace needlesteer
