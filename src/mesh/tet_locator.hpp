#pragma once
#include "core/layers.hpp"
// Point location in a tetrahedral mesh: which tet contains a world point, and its barycentric
// coordinates. A uniform grid of tet bounding boxes makes a query O(1) on average.
// Build it on the rest positions (material points of the shaft constraints) or on any current
// node positions (embedding a trajectory in the deformed configuration): same class.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace needlesteer::mesh {

struct TetLocation {
  int tet = -1;                                    // element index
  Eigen::Vector4d bary = Eigen::Vector4d::Zero();  // weights of the tet's 4 nodes, sum 1
  /// World point of this location for node positions `x` ((3n) m, node-major).
  Vec3 point(const std::vector<Tet>& tets, const Eigen::VectorXd& x) const;
};

/// Barycentric coordinates of p in tet (a, b, c, d) (not clamped; all >= 0 inside).
Eigen::Vector4d barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

class TetLocator {
 public:
  /// `mesh` must outlive the locator (its tets are referenced, positions copied).
  /// Grid over the tets of `mesh` with node positions `positions` ((3n) m, node-major).
  TetLocator(const TetMesh& mesh, const Eigen::VectorXd& positions);
  /// Grid over the rest positions of `mesh`.
  explicit TetLocator(const TetMesh& mesh);

  /// The tet containing p (barycentric coordinates >= -tol), or nullopt when p is outside.
  std::optional<TetLocation> locate(const Vec3& p, double tol = 1e-10) const;
  /// The containing tet, or else the closest point of the mesh to p (on its surface; bary >= 0),
  /// for points on or just outside the surface. O(tets) when p is outside. Never fails.
  TetLocation locate_nearest(const Vec3& p) const;

 private:
  Vec3 position(int node) const { return positions_.segment<3>(3 * node); }
  int cell_index(int ix, int iy, int iz) const { return (iz * dims_[1] + iy) * dims_[0] + ix; }
  std::array<int, 3> cell_of(const Vec3& p) const;

  const std::vector<Tet>* tets_;
  Eigen::VectorXd positions_;
  Vec3 lo_, cell_size_;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> cell_start_;  // CSR: tets overlapping cell c are items[cell_start_[c] .. cell_start_[c+1])
  std::vector<int> items_;
};

/// Node positions of a mesh as one (3n) vector (m), node-major: x0 y0 z0 x1 ...
Eigen::VectorXd flatten_positions(const std::vector<Vec3>& nodes);

}  // namespace needlesteer::mesh
