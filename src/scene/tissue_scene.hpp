#pragma once
#include "core/layers.hpp"
// The scenario's immutable part (docs/model.md#scenarios): the tissue built from TissueConfig (mesh from
// the box generator, a Gmsh file or the liver phantom; the clamped face = Dirichlet nodes moving
// with the prescribed motion (the moving gel, respiration on the liver's diaphragm surface), the
// held face = Dirichlet nodes at rest; with tissue.skin a second body, the generated slab or a
// volume group of the mesh, held at its rim / on its skin.clamp group and moving by motion_gain
// times the clamp motion), the rest-frame point locator over every body, the entry point and
// entry direction. Built once per variant and shared read-only by all trials (the per-trial
// trajectory is drawn by scene/target_sampler.hpp).
#include <memory>
#include <string>
#include <vector>

#include "fem/tissue_model.hpp"
#include "mesh/tet_locator.hpp"
#include "scene/boundary_clearance.hpp"
#include "scene/boundary_motion.hpp"
#include "scene/path_shape.hpp"
#include "scene/scene_config.hpp"

namespace needlesteer::scene {

class TissueScene {
 public:
  /// Builds mesh, tissue model and locators. `base_dir` resolves a relative Gmsh file.
  /// InputError on a bad mesh, an unknown clamp or entry face, or a zero start direction.
  TissueScene(const TissueConfig& tissue, const NeedleStartConfig& start, const std::string& base_dir = "");
  TissueScene(const TissueScene&) = delete;
  TissueScene& operator=(const TissueScene&) = delete;

  const TissueModel& tissue() const { return *tissue_; }
  const std::shared_ptr<const TissueModel>& tissue_ptr() const { return tissue_; }
  const TetMesh& mesh() const { return tissue_->mesh(); }
  const TetLocator& rest_locator() const { return *locator_; }
  /// With a skin: point location in the tissue body alone (body 0, where targets lie); else null.
  const TetLocator* target_body_locator() const { return target_locator_.get(); }
  const BoundaryClearance& clearance() const { return clearance_; }
  const BoundaryMotion& motion() const { return motion_; }
  /// Entry point on the tissue surface (the skin's outer face with a skin), rest frame (m).
  const Vec3& entry_point() const { return entry_; }
  /// Unit entry direction (start.direction): the needle axis of the `normal` start.
  const Vec3& entry_direction() const { return direction_; }

  /// Rigid pose of the clamped nodes at time t (translation by the boundary motion).
  Pose clamp_pose(double t) const { return {motion_.displacement(t), Mat3::Identity()}; }
  /// Positions of every Dirichlet node at time t ((3 n_fixed) m, TissueModel::fixed_nodes()
  /// order): rest + gain * d(t), gain 1 on the clamp, 0 on the held face, skin.motion_gain on the skin.
  Eigen::VectorXd fixed_targets(double t) const;
  /// Displacement of the entry point at time t: the skin's held-node motion with a skin, else the clamp's.
  Vec3 entry_displacement(double t) const { return entry_gain_.cwiseProduct(motion_.displacement(t)); }
  /// Face tags the needle may touch and puncture (sim/sim_model.hpp): the entry face
  /// (start.entry_face, or the tag of the boundary face nearest to start.entry_point); with a mesh
  /// skin also every face group of body 0 (the liver may be entered anywhere on its surface).
  const std::vector<std::string>& puncture_faces() const { return puncture_faces_; }

  /// The needle base (EEF) pose at the start of a trial: the needle axis (the base frame's
  /// local x, fem/beam_model.hpp) is start.direction (orientation normal) or the trajectory's
  /// tangent at the entry (orientation trajectory); the tip sits tip_offset before the entry
  /// point along that axis, the base needle_length behind the tip.
  Pose needle_start_pose(const NeedleStartConfig& start, double needle_length, const PathShape& path) const;

 private:
  std::shared_ptr<const TissueModel> tissue_;
  std::unique_ptr<TetLocator> locator_;
  std::unique_ptr<TetMesh> target_mesh_;  // with a skin: body 0's own mesh, for target_locator_
  std::unique_ptr<TetLocator> target_locator_;
  BoundaryClearance clearance_;
  BoundaryMotion motion_;
  std::vector<Vec3> fixed_gain_;  // per Dirichlet node (fixed_nodes() order)
  Vec3 entry_gain_ = Vec3::Ones();
  std::vector<std::string> puncture_faces_;
  Vec3 entry_ = Vec3::Zero(), direction_ = Vec3::UnitX();
};

/// Area-weighted centre of the boundary faces tagged `name` (m). InputError for an unknown tag.
Vec3 face_centre(const TetMesh& mesh, const std::string& name);

}  // namespace needlesteer::scene
