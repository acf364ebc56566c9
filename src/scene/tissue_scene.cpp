#include "scene/tissue_scene.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"
#include "mesh/box_mesh.hpp"
#include "mesh/gmsh_import.hpp"
#include "scene/skin_layer.hpp"

#include <algorithm>
#include <limits>

namespace needlesteer::scene {

Vec3 face_centre(const TetMesh& mesh, const std::string& name) {
  const int tag = mesh.tag_id(name);
  Vec3 sum = Vec3::Zero();
  double area = 0.0;
  for (const BoundaryFace& f : mesh.faces) {
    if (f.tag != tag) continue;
    const Vec3& a = mesh.nodes[static_cast<size_t>(f.nodes[0])];
    const Vec3& b = mesh.nodes[static_cast<size_t>(f.nodes[1])];
    const Vec3& c = mesh.nodes[static_cast<size_t>(f.nodes[2])];
    const double A = 0.5 * (b - a).cross(c - a).norm();
    sum += A * (a + b + c) / 3.0;
    area += A;
  }
  if (!(area > 0.0)) throw InputError("start.entry_face", "face '" + name + "' has no area");
  return sum / area;
}

namespace {

/// Nodes of the face group `name`; an unknown name is an InputError at `key` listing the mesh's groups.
std::vector<int> group_nodes(const TetMesh& mesh, const std::string& name, const std::string& key) {
  try {
    return mesh.nodes_with_tag(name);
  } catch (const InputError& e) {
    if (!e.where().empty()) throw;
    throw InputError(key, e.what());
  }
}

/// The tag of the boundary face nearest to `p` (the entry face when only an entry point is given).
std::string nearest_face_tag(const TetMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  int tag = -1;
  for (const BoundaryFace& f : mesh.faces) {
    const double d = point_triangle_distance(p, mesh.nodes[static_cast<size_t>(f.nodes[0])],
                                             mesh.nodes[static_cast<size_t>(f.nodes[1])],
                                             mesh.nodes[static_cast<size_t>(f.nodes[2])]);
    if (d < best) {
      best = d;
      tag = f.tag;
    }
  }
  if (tag < 0) throw InputError("start.entry_point", "the tissue mesh has no boundary faces");
  return mesh.tag_names[static_cast<size_t>(tag)];
}

std::vector<int> merged(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

}  // namespace

TissueScene::TissueScene(const TissueConfig& tissue, const NeedleStartConfig& start, const std::string& base_dir)
    : clearance_(TetMesh{}), motion_(tissue.motion) {
  const bool box_skin = tissue.skin.thickness > 0.0, mesh_skin = !tissue.skin.volume.empty();
  if (box_skin && mesh_skin)
    throw InputError("tissue.skin.volume", "a skin from the mesh (volume '" + tissue.skin.volume +
                                               "') and a generated slab (thickness > 0) exclude each other");
  if (box_skin) skin_box(tissue.mesh, tissue.skin, start.entry_face);  // its input errors before loading a mesh
  std::vector<TetMesh> meshes =
      load_mesh_volumes(tissue.mesh,
                        mesh_skin ? std::vector<std::string>{tissue.mesh.volume, tissue.skin.volume}
                                  : std::vector<std::string>{tissue.mesh.volume},
                        base_dir);
  TetMesh mesh = std::move(meshes[0]);
  const std::vector<int> clamped = group_nodes(mesh, tissue.clamp, "tissue.clamp");
  if (clamped.empty()) throw InputError("tissue.clamp", "face '" + tissue.clamp + "' has no nodes");
  const std::vector<int> held =
      tissue.held.empty() ? std::vector<int>{} : group_nodes(mesh, tissue.held, "tissue.held");
  if (!tissue.held.empty() && held.empty()) throw InputError("tissue.held", "face '" + tissue.held + "' has no nodes");
  std::vector<int> fixed = merged(clamped, held);
  if (!(start.direction.norm() > 0.0)) throw InputError("start.direction", "must be a non-zero vector");
  direction_ = start.direction.normalized();
  std::vector<Vec3> gain0(mesh.nodes.size(), Vec3::Zero());
  for (int i : clamped) gain0[static_cast<size_t>(i)] = Vec3::Ones();
  puncture_faces_ = {start.entry_face};
  if (!box_skin && !mesh_skin) {
    entry_ = start.entry_face.empty() ? start.entry_point : face_centre(mesh, start.entry_face);
    tissue_ = std::make_shared<const TissueModel>(std::move(mesh), tissue.material, fixed);
  } else {
    // Body 0 the tissue, body 1 the skin; the needle enters at the skin's outer face centre.
    TetMesh skin =
        box_skin ? make_box_mesh(skin_box(tissue.mesh, tissue.skin, start.entry_face)) : std::move(meshes[1]);
    if (start.entry_face.empty())
      throw InputError("start.entry_face",
                       "with a skin the entry point is the centre of the skin's entry face: name it");
    entry_ = face_centre(skin, start.entry_face);
    std::vector<int> skin_clamped = box_skin ? skin_clamped_nodes(skin, tissue.skin, start.entry_face, tissue.clamp)
                                             : group_nodes(skin, tissue.skin.clamp, "tissue.skin.clamp");
    if (skin_clamped.empty())
      throw InputError("tissue.skin.clamp",
                       "the skin has no nodes on face '" +
                           (box_skin && tissue.skin.clamp == "tissue" ? tissue.clamp : tissue.skin.clamp) + "'");
    if (mesh_skin)
      for (const std::string& name : mesh.tag_names)
        if (name != start.entry_face) puncture_faces_.push_back(name);
    target_mesh_ = std::make_unique<TetMesh>(mesh);
    target_locator_ = std::make_unique<TetLocator>(*target_mesh_);
    entry_gain_ = tissue.skin.motion_gain;
    std::vector<TissueBody> bodies(2);
    bodies[0] = {std::move(mesh), tissue.material, fixed};
    bodies[1] = {std::move(skin), tissue.skin.material, std::move(skin_clamped)};
    tissue_ = std::make_shared<const TissueModel>(std::move(bodies));
  }
  for (int id : tissue_->fixed_nodes())  // body 0's merged ids are its own
    fixed_gain_.push_back(tissue_->body_of_node(id) == 0 ? gain0[static_cast<size_t>(id)] : tissue.skin.motion_gain);
  if (start.entry_face.empty()) puncture_faces_.front() = nearest_face_tag(tissue_->mesh(), entry_);
  locator_ = std::make_unique<TetLocator>(tissue_->mesh());
  clearance_ = BoundaryClearance(tissue_->mesh());
}

Eigen::VectorXd TissueScene::fixed_targets(double t) const {
  const Vec3 d = motion_.displacement(t);
  const std::vector<int>& fixed = tissue_->fixed_nodes();
  const Eigen::VectorXd& X0 = tissue_->rest_positions();
  Eigen::VectorXd x(3 * fixed.size());
  for (std::size_t k = 0; k < fixed.size(); ++k)
    x.segment<3>(3 * k) = X0.segment<3>(3 * fixed[k]) + fixed_gain_[k].cwiseProduct(d);
  return x;
}

Pose TissueScene::needle_start_pose(const NeedleStartConfig& start, double needle_length, const PathShape& path) const {
  const Vec3 axis = start.orientation == "trajectory" ? path.tangent(0.0) : direction_;
  const Vec3 tip = path.entry() - start.tip_offset * axis;
  return {tip - needle_length * axis, rotation_between(Vec3::UnitX(), axis)};
}

}  // namespace needlesteer::scene
