#include "scene/target_sampler.hpp"

#include <cmath>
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

}  // namespace needlesteer
