#include "mesh/gmsh_import.hpp"
#include "core/layers.hpp"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <unordered_map>

#include "core/error.hpp"
#include "mesh/box_mesh.hpp"
#include "mesh/liver_phantom.hpp"

namespace needlesteer::mesh {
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

namespace {

/// The model's physical groups of dimension `dim`, by name ("physical <tag>" when unnamed).
std::vector<std::pair<std::string, int>> named_groups(int dim) {
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, dim);
  std::vector<std::pair<std::string, int>> out;
  for (const auto& [d, ptag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(d, ptag, name);
    out.emplace_back(name.empty() ? "physical " + std::to_string(ptag) : name, ptag);
  }
  return out;
}

/// Entities of the 3D group `volume`; InputError listing the volume groups when absent.
std::vector<int> volume_entities(const std::string& where, const std::string& volume) {
  const auto groups = named_groups(3);
  std::string names;
  for (const auto& [name, ptag] : groups) {
    if (name == volume) {
      std::vector<int> entities;
      gmsh::model::getEntitiesForPhysicalGroup(3, ptag, entities);
      return entities;
    }
    names += (names.empty() ? "" : ", ") + name;
  }
  throw InputError(where, "the mesh has no volume (3D physical group) named '" + volume +
                              "'; it has: " + (names.empty() ? "none" : names));
}

/// A Gmsh element type taken as a simplex, and its node count.
struct SimplexType {
  int gmsh_type;
  std::size_t nodes;
};

/// The corner nodes (Gmsh node tags) of the elements of dimension `dim` in `entity` (-1: all)
/// whose type is one of `accepted`: N corners each, which lead an element's node list in Gmsh's
/// ordering. Other element types are passed over.
template <std::size_t N>
std::vector<std::array<std::size_t, N>> simplex_corners(int dim, int entity,
                                                        std::initializer_list<SimplexType> accepted) {
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elem_tags, elem_nodes;
  gmsh::model::mesh::getElements(types, elem_tags, elem_nodes, dim, entity);
  std::vector<std::array<std::size_t, N>> out;
  for (std::size_t k = 0; k < types.size(); ++k) {
    std::size_t per = 0;
    for (const SimplexType& a : accepted)
      if (a.gmsh_type == types[k]) per = a.nodes;
    if (per == 0) continue;
    for (std::size_t e = 0; e * per < elem_nodes[k].size(); ++e) {
      std::array<std::size_t, N> corners;
      std::copy_n(elem_nodes[k].begin() + static_cast<std::ptrdiff_t>(e * per), N, corners.begin());
      out.push_back(corners);
    }
  }
  return out;
}

}  // namespace

TetMesh tet_mesh_from_gmsh_model(const std::string& where, double scale, const std::string& volume) {
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(node_tags, coords, params, -1, -1, false, false);
  std::unordered_map<std::size_t, std::size_t> coord_index;
  for (std::size_t i = 0; i < node_tags.size(); ++i) coord_index[node_tags[i]] = i;

  std::vector<std::array<std::size_t, 4>> raw_tets;
  const std::vector<int> entities = volume.empty() ? std::vector<int>{-1} : volume_entities(where, volume);
  for (int entity : entities) {
    const auto corners = simplex_corners<4>(3, entity, {{kTet4, 4}, {kTet10, 10}});
    raw_tets.insert(raw_tets.end(), corners.begin(), corners.end());
  }
  if (raw_tets.empty())
    throw InputError(where, volume.empty() ? std::string("the mesh has no tetrahedra (a 3D mesh is required)")
                                           : "volume '" + volume + "' has no tetrahedra");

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
  for (const auto& [name, ptag] : named_groups(2)) {
    const int tag = static_cast<int>(mesh.tag_names.size());
    mesh.tag_names.push_back(name);
    std::vector<int> surfaces;
    gmsh::model::getEntitiesForPhysicalGroup(2, ptag, surfaces);
    for (int entity : surfaces) {
      for (const auto& corners : simplex_corners<3>(2, entity, {{kTri3, 3}, {kTri6, 6}})) {
        Tri tri;
        bool ok = true;
        for (int a = 0; a < 3; ++a) {
          const auto it = id_of.find(corners[static_cast<std::size_t>(a)]);
          ok = ok && it != id_of.end();
          if (ok) tri[a] = it->second;
        }
        if (!ok) continue;  // a surface triangle not on the tet mesh: nothing to tag
        std::array<int, 3> key = tri;
        std::sort(key.begin(), key.end());
        const auto it = outward.find(key);
        if (it == outward.end()) continue;  // not on this body's boundary (an interface inside it)
        mesh.faces.push_back({it->second, tag});
      }
    }
  }
  mesh.validate(where);
  return mesh;
}

namespace {

void open_gmsh_file(const std::string& path, double scale) {
  if (!(scale > 0)) throw InputError(path, "mesh scale must be positive");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "mesh file not found");
  try {
    gmsh::open(path);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("Gmsh cannot read the mesh file: ") + e.what());
  } catch (const std::string& e) {
    throw InputError(path, "Gmsh cannot read the mesh file: " + e);
  } catch (...) {
    throw InputError(path, "Gmsh cannot read the mesh file");
  }
}

}  // namespace

TetMesh import_gmsh(const std::string& path, double scale) {
  GmshSession session;
  open_gmsh_file(path, scale);
  return tet_mesh_from_gmsh_model(path, scale);
}

std::vector<TetMesh> load_mesh_volumes(const MeshConfig& config, const std::vector<std::string>& volumes,
                                       const std::string& base_dir) {
  std::vector<TetMesh> meshes;
  if (config.source == "box") {
    for (const std::string& v : volumes) {
      if (!v.empty())
        throw InputError("tissue.mesh.volume", "a box mesh has no volume groups (got '" + v + "'): leave it empty");
      meshes.push_back(make_box_mesh(config));
    }
    return meshes;
  }
  GmshSession session;
  std::string where;
  double scale = 1.0;
  if (config.source == "gmsh") {
    if (config.file.empty()) throw InputError("mesh.file", "a Gmsh mesh file is required for source: gmsh");
    std::filesystem::path p(config.file);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    where = p.string();
    scale = config.scale;
    open_gmsh_file(where, scale);
  } else if (config.source == "liver_phantom") {
    where = "liver_phantom";
    make_liver_phantom_model(config);
  } else {
    throw InputError("mesh.source", "unknown mesh source \"" + config.source + "\" (box | gmsh | liver_phantom)");
  }
  for (const std::string& v : volumes) meshes.push_back(tet_mesh_from_gmsh_model(where, scale, v));
  return meshes;
}

TetMesh load_mesh(const MeshConfig& config, const std::string& base_dir) {
  return std::move(load_mesh_volumes(config, {config.volume}, base_dir).front());
}

}  // namespace needlesteer::mesh
