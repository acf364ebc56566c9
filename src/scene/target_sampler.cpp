#include "scene/target_sampler.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

#include "core/error.hpp"

namespace needlesteer::scene {
namespace {

// Rest-frame path checks: inside everywhere (sampled every 2 mm; with a target body, inside it
// from the first sample in it on), the target clear of the boundary.
bool acceptable(const PathShape& p, const TargetConfig& targets, const TetLocator& locator,
                const BoundaryClearance& clearance, const Vec3& direction, const TetLocator* target_body) {
  const Vec3 end = p.end();
  const TetLocator& end_locator = target_body ? *target_body : locator;
  if (!end_locator.locate(end) || clearance(end) < targets.boundary_margin) return false;
  const double chord_angle = std::atan2((end - p.entry()).cross(direction).norm(), (end - p.entry()).dot(direction));
  if (chord_angle > targets.max_angle + 1e-12) return false;
  const int n = static_cast<int>(std::ceil(p.length() / 2e-3));
  bool in_target = false;
  for (int i = 1; i < n; ++i) {
    const Vec3 q = p.point(p.length() * i / n);
    if (!target_body) {
      if (!locator.locate(q)) return false;
      continue;
    }
    const bool inside = target_body->locate(q).has_value();
    if (in_target && !inside) return false;
    in_target = in_target || inside;
  }
  return true;
}

}  // namespace

PathShape sample_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets,
                            const TetLocator& rest_locator, const BoundaryClearance& clearance, const Vec3& entry,
                            const Vec3& direction, Rng& rng, const TetLocator* target_body) {
  using std::numbers::pi;
  const Vec3 d = direction.normalized();
  const Vec3 u = d.unitOrthogonal(), w = d.cross(u);
  const bool arc = trajectory.shape == "arc";
  if (arc && !(trajectory.max_curvature >= trajectory.min_curvature))
    throw InputError("trajectory", "max_curvature must be >= min_curvature");
  for (int attempt = 0; attempt < targets.max_attempts; ++attempt) {
    const double phi = rng.uniform(0.0, 2.0 * pi);
    const Vec3 radial = std::cos(phi) * u + std::sin(phi) * w;
    PathShape p = [&] {
      if (arc) {
        const double kappa = rng.uniform(trajectory.min_curvature, trajectory.max_curvature);
        return PathShape::arc(entry, d, radial, kappa, trajectory.length);
      }
      const double cos_theta = rng.uniform(std::cos(targets.max_angle), 1.0);
      const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
      return PathShape::straight(entry, cos_theta * d + sin_theta * radial, trajectory.length);
    }();
    if (acceptable(p, targets, rest_locator, clearance, d, target_body)) return p;
  }
  throw InputError("targets",
                   "no acceptable target in " + std::to_string(targets.max_attempts) +
                       " draws: the trajectory length, cone angle and boundary margin leave no room inside the mesh");
}

PathShape sample_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene,
                            Rng& rng) {
  return sample_trajectory(trajectory, targets, scene.rest_locator(), scene.clearance(), scene.entry_point(),
                           scene.entry_direction(), rng, scene.target_body_locator());
}

int grid_cell(int trial_index, int cells) {
  // The golden-ratio stride, made coprime with the cell count so that the map is a bijection.
  int stride = std::max(1, static_cast<int>(std::lround(cells * 0.6180339887498949)));
  while (std::gcd(stride, cells) != 1) ++stride;
  return static_cast<int>((static_cast<long long>(trial_index) * stride) % cells);
}

PathShape grid_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene,
                          int trial_index) {
  if (trajectory.shape != "straight")
    throw InputError("targets.sampling", "grid needs trajectory.shape straight (got '" + trajectory.shape + "')");
  const int n = targets.grid_u * targets.grid_v;
  if (trial_index < 0 || trial_index >= n)
    throw InputError("targets.sampling", "trial " + std::to_string(trial_index) + " is beyond the " +
                                             std::to_string(targets.grid_u) + " x " + std::to_string(targets.grid_v) +
                                             " target grid (study.trials must be <= " + std::to_string(n) + ")");
  const auto angle = [&](int k, int count) { return targets.max_angle * (2.0 * (k + 0.5) / count - 1.0); };
  const int cell = grid_cell(trial_index, n);
  const Vec3 d = scene.entry_direction().normalized();
  const Vec3 u = d.unitOrthogonal(), w = d.cross(u);
  const double au = angle(cell % targets.grid_u, targets.grid_u);
  const double av = angle(cell / targets.grid_u, targets.grid_v);
  const Vec3 dir = (d + std::tan(au) * u + std::tan(av) * w).normalized();
  PathShape p = PathShape::straight(scene.entry_point(), dir, trajectory.length);
  TargetConfig no_cone = targets;
  no_cone.max_angle = std::numbers::pi;
  if (!acceptable(p, no_cone, scene.rest_locator(), scene.clearance(), d, scene.target_body_locator()))
    throw InputError("targets", "grid target " + std::to_string(trial_index) + " (angles " + std::to_string(au) + ", " +
                                    std::to_string(av) +
                                    " rad) lies outside the tissue or within boundary_margin of "
                                    "its boundary: reduce targets.max_angle or trajectory.length");
  return p;
}

namespace {

bool region_path_ok(const PathShape& p, const TargetConfig& targets, const TissueScene& scene) {
  return acceptable(p, targets, scene.rest_locator(), scene.clearance(), scene.entry_direction(),
                    scene.target_body_locator());
}

PathShape path_to(const TissueScene& scene, const Vec3& target) {
  const Vec3 chord = target - scene.entry_point();
  if (!(chord.norm() > 0.0)) throw InputError("targets.centre", "a target coincides with the entry point");
  return PathShape::straight(scene.entry_point(), chord.normalized(), chord.norm());
}

}  // namespace

PathShape region_trajectory(const TargetConfig& targets, const TissueScene& scene, Rng& rng) {
  for (int attempt = 0; attempt < targets.max_attempts; ++attempt) {
    const Vec3 q(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    if (q.squaredNorm() > 1.0) continue;  // uniform in the ball by rejection from the cube
    const PathShape p = path_to(scene, targets.centre + targets.radius * q);
    if (region_path_ok(p, targets, scene)) return p;
  }
  throw InputError("targets", "no acceptable tumour in " + std::to_string(targets.max_attempts) +
                                  " draws: the ball (targets.centre, targets.radius) lies outside the target body or "
                                  "within boundary_margin of its boundary, or beyond max_angle");
}

std::vector<Vec3> region_lattice(const TargetConfig& targets) {
  const int n = targets.grid_u;
  std::vector<Vec3> points;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 q((2.0 * (i + 0.5) / n - 1.0), (2.0 * (j + 0.5) / n - 1.0), (2.0 * (k + 0.5) / n - 1.0));
        if (q.squaredNorm() <= 1.0) points.push_back(targets.centre + targets.radius * q);
      }
  return points;
}

PathShape region_grid_trajectory(const TargetConfig& targets, const TissueScene& scene, int trial_index) {
  const std::vector<Vec3> lattice = region_lattice(targets);
  const int m = static_cast<int>(lattice.size());
  if (trial_index < 0 || trial_index >= m)
    throw InputError("targets.sampling", "trial " + std::to_string(trial_index) + " is beyond the " +
                                             std::to_string(m) + " lattice points of the region (grid_u " +
                                             std::to_string(targets.grid_u) +
                                             "; study.trials must be <= " + std::to_string(m) + ")");
  const Vec3& q = lattice[static_cast<size_t>(grid_cell(trial_index, m))];
  PathShape p = path_to(scene, q);
  if (!region_path_ok(p, targets, scene))
    throw InputError("targets", "region lattice point " + std::to_string(trial_index) +
                                    " lies outside the target body, within boundary_margin of its boundary or beyond "
                                    "max_angle: reduce targets.radius or move targets.centre");
  return p;
}

PathShape trial_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene,
                           std::uint64_t trial_seed, int trial_index) {
  Rng rng = trajectory_rng(trial_seed, trial_index);
  if (targets.sampling == "grid") return grid_trajectory(trajectory, targets, scene, trial_index);
  if (targets.sampling == "region") return region_trajectory(targets, scene, rng);
  if (targets.sampling == "region_grid") return region_grid_trajectory(targets, scene, trial_index);
  return sample_trajectory(trajectory, targets, scene, rng);
}

double longest_path(const TrajectoryConfig& trajectory, const TargetConfig& targets, const TissueScene& scene) {
  if (region_targets(targets)) return (targets.centre - scene.entry_point()).norm() + targets.radius;
  return trajectory.length;
}

}  // namespace needlesteer::scene
