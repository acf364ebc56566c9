#include "scene/embedded_trajectory.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace needlesteer::scene {

EmbeddedTrajectory::EmbeddedTrajectory(const PathShape& shape, const TetMesh& mesh, const TetLocator& rest_locator,
                                       double spacing)
    : shape_(shape), tets_(&mesh.tets) {
  if (!(spacing > 0.0)) throw InputError("trajectory", "sample spacing must be positive");
  const int n = std::max(2, static_cast<int>(std::ceil(shape.length() / spacing - 1e-9)) + 1);
  samples_.reserve(static_cast<size_t>(n));
  abscissae_.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double s = std::min(shape.length(), i * spacing);
    abscissae_.push_back(s);
    samples_.push_back(rest_locator.locate_nearest(shape.point(s)));
  }
  // Free-space samples: farther than this from their nearest mesh point (m); surface samples
  // (the entry point) are within round-off of it.
  constexpr double kFree = 1e-6;
  const Eigen::VectorXd X0 = flatten_positions(mesh.nodes);
  std::vector<char> is_free(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    is_free[static_cast<size_t>(i)] =
        (samples_[static_cast<size_t>(i)].point(*tets_, X0) - shape.point(abscissae_[static_cast<size_t>(i)])).norm() >
        kFree;
  free_.assign(static_cast<size_t>(n), FreeSample{});
  for (int i = 0; i < n; ++i) {
    if (!is_free[static_cast<size_t>(i)]) continue;
    int a = i, b = i;
    while (a >= 0 && is_free[static_cast<size_t>(a)]) --a;
    while (b < n && is_free[static_cast<size_t>(b)]) ++b;
    if (a < 0 || b >= n) continue;  // not between two embedded samples: keep the nearest tet
    const double sa = abscissae_[static_cast<size_t>(a)], sb = abscissae_[static_cast<size_t>(b)];
    free_[static_cast<size_t>(i)] = {a, b, (abscissae_[static_cast<size_t>(i)] - sa) / (sb - sa)};
  }
}

Vec3 EmbeddedTrajectory::sample(int i, const Eigen::VectorXd& x) const {
  const FreeSample& f = free_[static_cast<size_t>(i)];
  if (f.before < 0) return samples_[static_cast<size_t>(i)].point(*tets_, x);
  return (1.0 - f.u) * samples_[static_cast<size_t>(f.before)].point(*tets_, x) +
         f.u * samples_[static_cast<size_t>(f.after)].point(*tets_, x);
}

int EmbeddedTrajectory::segment_of(double s) const {
  const auto it = std::upper_bound(abscissae_.begin(), abscissae_.end(), s);
  const int i = static_cast<int>(it - abscissae_.begin()) - 1;
  return std::clamp(i, 0, sample_count() - 2);
}

Vec3 EmbeddedTrajectory::point(double s, const Eigen::VectorXd& x) const {
  s = std::clamp(s, 0.0, length());
  const int i = segment_of(s);
  const double a = abscissae_[static_cast<size_t>(i)], b = abscissae_[static_cast<size_t>(i) + 1];
  const double u = (s - a) / (b - a);
  return (1.0 - u) * sample(i, x) + u * sample(i + 1, x);
}

Vec3 EmbeddedTrajectory::sample_tangent(int i, const Eigen::VectorXd& x) const {
  const int n = sample_count();
  if (n == 2) return (sample(1, x) - sample(0, x)).normalized();
  // Derivative of the quadratic through three neighbouring samples (second order, also at the
  // ends, where a one-sided chord would be off by half the turning angle of a segment).
  const int c = std::clamp(i, 1, n - 2);
  const double s0 = abscissae_[static_cast<size_t>(c) - 1], s1 = abscissae_[static_cast<size_t>(c)],
               s2 = abscissae_[static_cast<size_t>(c) + 1], s = abscissae_[static_cast<size_t>(i)];
  // d/ds of the Lagrange basis at s.
  const double w0 = ((s - s1) + (s - s2)) / ((s0 - s1) * (s0 - s2));
  const double w1 = ((s - s0) + (s - s2)) / ((s1 - s0) * (s1 - s2));
  const double w2 = ((s - s0) + (s - s1)) / ((s2 - s0) * (s2 - s1));
  return (w0 * sample(c - 1, x) + w1 * sample(c, x) + w2 * sample(c + 1, x)).normalized();
}

Vec3 EmbeddedTrajectory::tangent(double s, const Eigen::VectorXd& x) const {
  s = std::clamp(s, 0.0, length());
  const int i = segment_of(s);
  const double a = abscissae_[static_cast<size_t>(i)], b = abscissae_[static_cast<size_t>(i) + 1];
  const double u = (s - a) / (b - a);
  const Vec3 t = (1.0 - u) * sample_tangent(i, x) + u * sample_tangent(i + 1, x);
  if (!(t.norm() > 0.0)) throw NumericalError("trajectory: degenerate deformed tangent");
  return t.normalized();
}

double EmbeddedTrajectory::abscissa_of(const Vec3& p, const Eigen::VectorXd& x) const {
  double best_d2 = std::numeric_limits<double>::infinity(), best_s = 0.0;
  Vec3 a = sample(0, x);
  for (int i = 0; i + 1 < sample_count(); ++i) {
    const Vec3 b = sample(i + 1, x), ab = b - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (p - (a + u * ab)).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      const double sa = abscissae_[static_cast<size_t>(i)], sb = abscissae_[static_cast<size_t>(i) + 1];
      best_s = sa + u * (sb - sa);
    }
    a = b;
  }
  if (best_s == 0.0) {
    const Vec3 e = sample(0, x), t0 = sample_tangent(0, x);
    best_s = std::min(0.0, (p - e).dot(t0));
  }
  return best_s;
}

void EmbeddedTrajectory::polyline(const Eigen::VectorXd& x, std::vector<Vec3>& out) const {
  out.resize(samples_.size());
  for (int i = 0; i < sample_count(); ++i) out[static_cast<size_t>(i)] = sample(i, x);
}

}  // namespace needlesteer::scene
