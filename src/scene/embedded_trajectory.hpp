#pragma once
#include "core/layers.hpp"
// A trajectory embedded in the tissue's material frame (docs/model.md#scenarios): the rest-frame path is
// sampled every `spacing` along its arc length, each sample is embedded by barycentric
// coordinates in its rest tetrahedron, and the deformed path at any time is the polyline through
// the samples' current positions. So the trajectory (and the target at its end) moves and
// deforms with the tissue, exactly affinely within each tetrahedron.
// Positions x are the tissue's node positions ((3n) m, node-major). The mesh must outlive this.
// Samples slightly outside the mesh (the entry point on the surface) use the nearest tet. Samples
// in free space (between two bodies: the gap under a skin) are carried by the two nearest samples
// embedded before and after them along the path, interpolated by arc length.
#include <vector>

#include <Eigen/Core>

#include "mesh/tet_locator.hpp"
#include "scene/path_shape.hpp"

namespace needlesteer::scene {

class EmbeddedTrajectory {
 public:
  /// `spacing` (m) between embedded samples; the last interval may be shorter.
  EmbeddedTrajectory(const PathShape& shape, const TetMesh& mesh, const TetLocator& rest_locator,
                     double spacing = 1e-3);

  double length() const { return shape_.length(); }
  const PathShape& rest_shape() const { return shape_; }
  int sample_count() const { return static_cast<int>(samples_.size()); }
  /// Rest arc length of sample i (m).
  double sample_abscissa(int i) const { return abscissae_[static_cast<size_t>(i)]; }

  /// Deformed position at rest arc length s in [0, length] (clamped), linear between samples.
  Vec3 point(double s, const Eigen::VectorXd& x) const;
  /// Deformed unit tangent at s: second-order difference tangents at the samples, interpolated
  /// linearly and normalized, so it is continuous along the path.
  Vec3 tangent(double s, const Eigen::VectorXd& x) const;
  /// Rest arc length of the path point closest to p; before the entry point the (negative)
  /// distance along the entry tangent. This is the insertion depth of a tip at p.
  double abscissa_of(const Vec3& p, const Eigen::VectorXd& x) const;
  /// Deformed sample positions (for rendering).
  void polyline(const Eigen::VectorXd& x, std::vector<Vec3>& out) const;

 private:
  Vec3 sample(int i, const Eigen::VectorXd& x) const;
  Vec3 sample_tangent(int i, const Eigen::VectorXd& x) const;
  int segment_of(double s) const;  // i with abscissae_[i] <= s <= abscissae_[i + 1]

  PathShape shape_;
  const std::vector<Tet>* tets_;  // the mesh's tets
  std::vector<TetLocation> samples_;
  struct FreeSample {  // a sample in free space: (1 - u) * sample before + u * sample after
    int before = -1, after = -1;
    double u = 0.0;
  };
  std::vector<FreeSample> free_;  // per sample; before < 0: embedded in its own tet
  std::vector<double> abscissae_;
};

/// The virtual target sliding along the trajectory from the entry point at `speed` (m/s):
/// its rest arc length at time t, clamped to the trajectory's length.
inline double virtual_target_abscissa(double t, double speed, double length) {
  const double s = speed * t;
  return s < 0.0 ? 0.0 : (s > length ? length : s);
}

}  // namespace needlesteer::scene
