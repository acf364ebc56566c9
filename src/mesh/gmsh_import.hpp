#pragma once
#include "core/layers.hpp"
// Import of Gmsh meshes (.msh) through the Gmsh C++ API. Linear tets (type 4) become the
// elements; triangles (type 2) in 2D physical groups become tagged boundary faces named by
// their physical names ("physical <tag>" when unnamed). Gmsh is not thread-safe: every call is
// serialized by one process-wide mutex, and Gmsh prints nothing (General.Terminal = 0).
#include <mutex>
#include <string>
#include <vector>

#include "mesh/mesh_config.hpp"
#include "mesh/tet_mesh.hpp"

namespace needlesteer::mesh {

/// Scoped use of the Gmsh API: holds the process-wide Gmsh mutex, initializes Gmsh silently
/// (General.Terminal = 0, no config files) and finalizes it on destruction. Every use of gmsh::
/// in the program (import, phantom generation, tests writing .msh files) goes through one.
class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
};

/// Mesh of the current Gmsh model (inside a GmshSession); `where` names the source in errors.
/// `volume` non-empty: only the tets of the 3D physical group of that name (InputError listing the
/// model's volume groups when it has none of that name); the 2D groups tag the boundary faces of
/// that body only.
TetMesh tet_mesh_from_gmsh_model(const std::string& where, double scale = 1.0, const std::string& volume = "");

/// Reads `path`; coordinates are multiplied by `scale` (to metres). Node ids are compacted to
/// the nodes used by tets; tets are reoriented to positive volume. InputError when the file is
/// missing or unreadable, has no tetrahedra, or has a degenerate element.
TetMesh import_gmsh(const std::string& path, double scale = 1.0);

/// Mesh from a MeshConfig: the box generator, a Gmsh file (relative paths resolved against
/// `base_dir`, usually the study file's folder) or the liver phantom; config.volume picks a 3D
/// physical group.
TetMesh load_mesh(const MeshConfig& config, const std::string& base_dir = "");
/// One mesh per named 3D physical group (config.volume is ignored), from one read of the Gmsh file
/// or one phantom build: the bodies of a multi-body tissue (the liver and the skin).
std::vector<TetMesh> load_mesh_volumes(const MeshConfig& config, const std::vector<std::string>& volumes,
                                       const std::string& base_dir = "");

}  // namespace needlesteer::mesh
