#include "mesh/gmsh_import.hpp"

#include <gmsh.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <unordered_map>

#include "core/error.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer {
namespace {

std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

// Gmsh element types: 4 = 4-node tet, 11 = 10-node tet (corners first), 2 = 3-node triangle,
// 9 = 6-node triangle (corners first).
constexpr int kTet4 = 4, kTet10 = 11, kTri3 = 2, kTri6 = 9;

}  // namespace

GmshSession::GmshSession() : lock_(gmsh_mutex()) {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 0);
}

GmshSession::~GmshSession() { gmsh::finalize(); }

TetMesh tet_mesh_from_gmsh_model(const std::string& where, double scale) {
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(node_tags, coords, params, -1, -1, false, false);
  std::unordered_map<std::size_t, std::size_t> coord_index;
  for (std::size_t i = 0; i < node_tags.size(); ++i) coord_index[node_tags[i]] = i;

  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elem_tags, elem_nodes;
  gmsh::model::mesh::getElements(types, elem_tags, elem_nodes, 3, -1);
  std::vector<std::array<std::size_t, 4>> raw_tets;
  for (std::size_t k = 0; k < types.size(); ++k) {
    const int per = types[k] == kTet4 ? 4 : types[k] == kTet10 ? 10 : 0;
    if (per == 0) continue;
    for (std::size_t e = 0; e * per < elem_nodes[k].size(); ++e)
      raw_tets.push_back({elem_nodes[k][e * per], elem_nodes[k][e * per + 1], elem_nodes[k][e * per + 2],
                          elem_nodes[k][e * per + 3]});
  }
  if (raw_tets.empty()) throw InputError(where, "the mesh has no tetrahedra (a 3D mesh is required)");

  // Compact numbering: the nodes used by tets, in increasing Gmsh tag order (deterministic).
  std::vector<std::size_t> used;
  for (const auto& t : raw_tets) used.insert(used.end(), t.begin(), t.end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::unordered_map<std::size_t, int> id_of;
  TetMesh mesh;
  mesh.nodes.reserve(used.size());
  for (std::size_t tag : used) {
    const auto it = coord_index.find(tag);
    if (it == coord_index.end()) throw InputError(where, "tetrahedron references missing node " + std::to_string(tag));
    id_of[tag] = static_cast<int>(mesh.nodes.size());
    mesh.nodes.push_back(scale * Vec3(coords[3 * it->second], coords[3 * it->second + 1], coords[3 * it->second + 2]));
  }
  for (const auto& rt : raw_tets) {
    Tet t{id_of[rt[0]], id_of[rt[1]], id_of[rt[2]], id_of[rt[3]]};
    if (signed_tet_volume(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]], mesh.nodes[t[3]]) < 0)
      std::swap(t[1], t[2]);
    mesh.tets.push_back(t);
  }

  // Outward orientation of boundary triangles, to orient the tagged ones consistently.
  std::map<std::array<int, 3>, Tri> outward;
  for (const Tri& tri : boundary_triangles(mesh.tets)) {
    std::array<int, 3> key = tri;
    std::sort(key.begin(), key.end());
    outward[key] = tri;
  }
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 2);
  for (const auto& [dim, ptag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, ptag, name);
    if (name.empty()) name = "physical " + std::to_string(ptag);
    const int tag = static_cast<int>(mesh.tag_names.size());
    mesh.tag_names.push_back(name);
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(dim, ptag, entities);
    for (int entity : entities) {
      std::vector<int> ftypes;
      std::vector<std::vector<std::size_t>> ftags, fnodes;
      gmsh::model::mesh::getElements(ftypes, ftags, fnodes, 2, entity);
      for (std::size_t k = 0; k < ftypes.size(); ++k) {
        const int per = ftypes[k] == kTri3 ? 3 : ftypes[k] == kTri6 ? 6 : 0;
        if (per == 0) continue;
        for (std::size_t f = 0; f * per < fnodes[k].size(); ++f) {
          Tri tri;
          bool ok = true;
          for (int a = 0; a < 3; ++a) {
            const auto it = id_of.find(fnodes[k][f * per + a]);
            ok = ok && it != id_of.end();
            if (ok) tri[a] = it->second;
          }
          if (!ok) continue;  // a surface triangle not on the tet mesh: nothing to tag
          std::array<int, 3> key = tri;
          std::sort(key.begin(), key.end());
          if (const auto it = outward.find(key); it != outward.end()) tri = it->second;
          mesh.faces.push_back({tri, tag});
        }
      }
    }
  }
  mesh.validate(where);
  return mesh;
}

TetMesh import_gmsh(const std::string& path, double scale) {
  if (!(scale > 0)) throw InputError(path, "mesh scale must be positive");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "mesh file not found");
  GmshSession session;
  try {
    gmsh::open(path);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("Gmsh cannot read the mesh file: ") + e.what());
  } catch (...) {
    throw InputError(path, "Gmsh cannot read the mesh file");
  }
  return tet_mesh_from_gmsh_model(path, scale);
}

TetMesh load_mesh(const MeshConfig& config, const std::string& base_dir) {
  if (config.source == "box") return make_box_mesh(config);
  if (config.source == "gmsh") {
    if (config.file.empty()) throw InputError("mesh.file", "a Gmsh mesh file is required for source: gmsh");
    std::filesystem::path p(config.file);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    return import_gmsh(p.string(), config.scale);
  }
  throw InputError("mesh.source", "unknown mesh source \"" + config.source + "\" (box | gmsh)");
}

}  // namespace needlesteer
