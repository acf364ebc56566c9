#include "mesh/tet_mesh.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"

namespace needlesteer::mesh {

double signed_tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

double TetMesh::tet_volume(int e) const {
  const Tet& t = tets[e];
  return signed_tet_volume(nodes[t[0]], nodes[t[1]], nodes[t[2]], nodes[t[3]]);
}

double TetMesh::total_volume() const {
  double v = 0;
  for (int e = 0; e < num_tets(); ++e) v += tet_volume(e);
  return v;
}

int TetMesh::tag_id(std::string_view name) const {
  for (int i = 0; i < static_cast<int>(tag_names.size()); ++i)
    if (tag_names[i] == name) return i;
  std::ostringstream known;
  for (std::size_t i = 0; i < tag_names.size(); ++i) known << (i ? ", " : "") << '"' << tag_names[i] << '"';
  throw InputError("", "unknown mesh face tag \"" + std::string(name) +
                           "\" (known tags: " + (tag_names.empty() ? std::string("none") : known.str()) + ")");
}

std::vector<int> TetMesh::nodes_with_tag(std::string_view name) const {
  const int tag = tag_id(name);
  std::vector<int> ids;
  for (const BoundaryFace& f : faces)
    if (f.tag == tag) ids.insert(ids.end(), f.nodes.begin(), f.nodes.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

void TetMesh::validate(std::string_view where, double min_volume_ratio) const {
  const std::string w(where);
  if (tets.empty()) throw InputError(w, "mesh has no tetrahedra");
  for (const Vec3& p : nodes)
    if (!p.allFinite()) throw InputError(w, "mesh has a non-finite node coordinate");
  for (int e = 0; e < num_tets(); ++e)
    for (int id : tets[e])
      if (id < 0 || id >= num_nodes())
        throw InputError(w, "tetrahedron " + std::to_string(e) + " references node " + std::to_string(id) +
                                " outside 0.." + std::to_string(num_nodes() - 1));
  for (const BoundaryFace& f : faces) {
    for (int id : f.nodes)
      if (id < 0 || id >= num_nodes()) throw InputError(w, "boundary face references a missing node");
    if (f.tag < 0 || f.tag >= static_cast<int>(tag_names.size()))
      throw InputError(w, "boundary face has an unknown tag id " + std::to_string(f.tag));
  }
  double sum = 0;
  for (int e = 0; e < num_tets(); ++e) sum += std::abs(tet_volume(e));
  const double floor = min_volume_ratio * sum / num_tets();
  for (int e = 0; e < num_tets(); ++e) {
    const double v = tet_volume(e);
    if (!(v > floor)) {
      std::ostringstream msg;
      msg << (v < 0 ? "inverted" : "degenerate") << " tetrahedron " << e << " (nodes " << tets[e][0] << ' '
          << tets[e][1] << ' ' << tets[e][2] << ' ' << tets[e][3] << ", volume " << v << " m^3)";
      throw InputError(w, msg.str());
    }
  }
}

std::vector<Tri> boundary_triangles(const std::vector<Tet>& tets) {
  // Local faces with outward normals for a positively oriented tet (0,1,2,3).
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  struct Item {
    std::array<int, 3> key;
    int tet, face;
  };
  std::vector<Item> items;
  items.reserve(4 * tets.size());
  for (int e = 0; e < static_cast<int>(tets.size()); ++e)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> k{tets[e][kFace[f][0]], tets[e][kFace[f][1]], tets[e][kFace[f][2]]};
      std::sort(k.begin(), k.end());
      items.push_back({k, e, f});
    }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.key != b.key ? a.key < b.key : (a.tet != b.tet ? a.tet < b.tet : a.face < b.face);
  });
  std::vector<std::pair<int, int>> owners;  // (tet, face) of the unshared faces
  for (std::size_t i = 0; i < items.size();) {
    std::size_t j = i;
    while (j < items.size() && items[j].key == items[i].key) ++j;
    if (j - i == 1) owners.emplace_back(items[i].tet, items[i].face);
    i = j;
  }
  std::sort(owners.begin(), owners.end());
  std::vector<Tri> out;
  out.reserve(owners.size());
  for (auto [e, f] : owners) out.push_back({tets[e][kFace[f][0]], tets[e][kFace[f][1]], tets[e][kFace[f][2]]});
  return out;
}

}  // namespace needlesteer::mesh
