#include "scene/gel_scene.hpp"

#include "core/error.hpp"
#include "mesh/box_mesh.hpp"
#include "mesh/gmsh_import.hpp"
#include "scene/skin_layer.hpp"

namespace needlesteer {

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

GelScene::GelScene(const TissueConfig& tissue, const NeedleStartConfig& start, const std::string& base_dir)
    : clearance_(TetMesh{}), motion_(tissue.motion) {
  const bool skin = tissue.skin.thickness > 0.0;
  if (skin) skin_box(tissue.mesh, tissue.skin, start.entry_face);  // its input errors before loading a mesh
  TetMesh mesh = load_mesh(tissue.mesh, base_dir);
  const std::vector<int> clamped = mesh.nodes_with_tag(tissue.clamp);
  if (clamped.empty()) throw InputError("tissue.clamp", "face '" + tissue.clamp + "' has no nodes");
  if (!(start.direction.norm() > 0.0)) throw InputError("start.direction", "must be a non-zero vector");
  direction_ = start.direction.normalized();
  entry_ = start.entry_face.empty() ? start.entry_point : face_centre(mesh, start.entry_face);
  if (!skin) {
    tissue_ = std::make_shared<const TissueModel>(std::move(mesh), tissue.material, clamped);
  } else {
    // Body 0 the tissue, body 1 the skin; the needle enters at the skin's outer face centre.
    TetMesh skin = make_box_mesh(skin_box(tissue.mesh, tissue.skin, start.entry_face));
    entry_ = face_centre(skin, start.entry_face);
    std::vector<int> skin_clamped = skin_clamped_nodes(skin, tissue.skin, start.entry_face, tissue.clamp);
    if (skin_clamped.empty())
      throw InputError("tissue.skin.clamp", "the skin has no nodes on face '" + tissue.clamp + "'");
    target_mesh_ = std::make_unique<TetMesh>(mesh);
    target_locator_ = std::make_unique<TetLocator>(*target_mesh_);
    std::vector<TissueBody> bodies(2);
    bodies[0] = {std::move(mesh), tissue.material, clamped};
    bodies[1] = {std::move(skin), tissue.skin.material, std::move(skin_clamped)};
    tissue_ = std::make_shared<const TissueModel>(std::move(bodies));
  }
  locator_ = std::make_unique<TetLocator>(tissue_->mesh());
  clearance_ = BoundaryClearance(tissue_->mesh());
}

Pose GelScene::needle_start_pose(const NeedleStartConfig& start, double needle_length, const PathShape& path) const {
  const Vec3 axis = start.orientation == "trajectory" ? path.tangent(0.0) : direction_;
  const Vec3 tip = path.entry() - start.tip_offset * axis;
  return {tip - needle_length * axis, rotation_between(Vec3::UnitX(), axis)};
}

}  // namespace needlesteer
