#include "scene/target_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace needlesteer {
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
                            const TetLocator& rest_locator, const BoundaryClearance& clearance,
                            const Vec3& entry, const Vec3& direction, Rng& rng, const TetLocator* target_body) {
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
  throw InputError("targets", "no acceptable target in " + std::to_string(targets.max_attempts) +
                                  " draws: the trajectory length, cone angle and boundary margin leave no room inside the mesh");
}

PathShape sample_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const GelScene& scene,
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

PathShape grid_trajectory(const TrajectoryConfig& trajectory, const TargetConfig& targets, const GelScene& scene,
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
                                    std::to_string(av) + " rad) lies outside the tissue or within boundary_margin of "
                                    "its boundary: reduce targets.max_angle or trajectory.length");
  return p;
}

}  // namespace needlesteer
