#pragma once
#include "core/layers.hpp"
// Per-trial trajectory and target sampling (paper Fig. 4, IV.B): the target lies
// trajectory.length from the entry point (straight: Euclidean; arc: along the arc, so every
// trial inserts the same length), within targets.max_angle of the entry direction, inside the
// gel (with a skin: inside the gel from where the path enters it) and at least
// targets.boundary_margin from the boundary. Samples that break a condition are
// rejected and drawn again (up to targets.max_attempts, then InputError: the settings leave no
// room for a target).
//   straight: direction uniform on the spherical cap of half-angle max_angle around the entry
//             direction (the cone of Fig. 4).
//   arc:      tangent at the entry = the entry direction (the needle starts along it); curvature
//             uniform in [min_curvature, max_curvature]; plane through the entry tangent at a
//             uniform angle around it; the chord entry -> target must lie within the cone.
#include <vector>

#include "core/rng.hpp"
#include "mesh/tet_locator.hpp"
#include "scene/boundary_clearance.hpp"
#include "scene/path_shape.hpp"
#include "scene/scene_config.hpp"
#include "scene/tissue_scene.hpp"

namespace needlesteer::scene {

/// Draws the rest-frame trajectory of one trial. `direction` is the unit entry direction.
/// `target_body` (several bodies: the body the targets lie in, e.g. the liver under the skin):
/// the path may pass outside the mesh (the space between bodies) until it enters that body, and
/// from there on must stay inside it; without it the whole path must lie inside the mesh.
PathShape sample_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets,
                            const TetLocator& rest_locator, const BoundaryClearance& clearance, const Vec3& entry,
                            const Vec3& direction, Rng& rng, const TetLocator* target_body = nullptr);
/// The same for a scene: its locators, clearance, entry point and direction.
PathShape sample_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene,
                            Rng& rng);

/// The grid cell of trial i among `cells`: (i * s) mod cells, s the integer nearest cells / phi
/// (golden ratio) made coprime with cells: a bijection whose every prefix of trials is spread
/// over the whole grid (a partial dataset, or a shard, still covers the region).
int grid_cell(int trial_index, int cells);

/// targets.sampling grid (paper III.A.1, Fig. 4: targets equally distributed in the far part of
/// the gel): trial i's straight trajectory points along the entry direction d deflected by the
/// angles (a_u, a_v) of grid point c = grid_cell(i) = (c mod grid_u, c / grid_u), a_k uniform over
/// [-max_angle, max_angle] (cell centres): direction ~ d + tan(a_u) u + tan(a_v) w, u and w the
/// axes normal to d. InputError for an arc trajectory, an index beyond the grid, or a grid point
/// outside the mesh or nearer than boundary_margin to its boundary (no cone check: the grid is a
/// square of angles).
PathShape grid_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene,
                          int trial_index);

/// targets.sampling region or region_grid: the path runs to a tumour in a ball, its length is the
/// tumour's distance (trajectory.length unused).
inline bool region_targets(const TargetConfig& targets) {
  return targets.sampling == "region" || targets.sampling == "region_grid";
}

/// targets.sampling region: the tumour uniform in the ball (targets.centre, targets.radius),
/// rejected until it lies in the target body, boundary_margin clear of its boundary, and the
/// straight path from the entry point to it is acceptable as for random targets (inside the
/// target body from where it enters it; chord within max_angle). region_grid: trial i's point is
/// lattice point grid_cell(i, m) of the m cell centres of a grid_u^3 lattice over the ball's cube
/// that lie in the ball (InputError beyond m, or for a point the path checks reject).
PathShape region_trajectory(const TargetConfig& targets, const TissueScene& scene, Rng& rng);
PathShape region_grid_trajectory(const TargetConfig& targets, const TissueScene& scene, int trial_index);
/// The region lattice points (rest frame), in lattice order.
std::vector<Vec3> region_lattice(const TargetConfig& targets);

/// Trial `trial_index`'s rest-frame path for any targets.sampling.
PathShape trial_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene,
                           std::uint64_t trial_seed, int trial_index);
/// An upper bound of the path length over all trials (the step cap): trajectory.length, or for
/// region sampling the distance from the entry point to the ball's far side.
double longest_path(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene);

/// The generator of trial `trial_index`'s trajectory from the trial's own seed (the runner's
/// per-trial seed already depends on study seed and index; the stream keeps it apart from other uses).
inline Rng trajectory_rng(std::uint64_t trial_seed, int trial_index) {
  return Rng::for_trial(trial_seed, rng_stream::kTarget, static_cast<std::uint64_t>(trial_index));
}

}  // namespace needlesteer::scene
