#pragma once
#include "core/layers.hpp"
// Distance from a point to a tetrahedral mesh's boundary (its boundary triangles, rest
// positions). Target sampling keeps targets this far inside the gel.
#include <vector>

#include "core/pose.hpp"
#include "mesh/tet_mesh.hpp"

namespace needlesteer::scene {

/// Distance from p to triangle (a, b, c) (m).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class BoundaryClearance {
 public:
  explicit BoundaryClearance(const TetMesh& mesh);
  /// Distance from p to the nearest boundary triangle (m); +inf for a mesh without faces.
  double operator()(const Vec3& p) const;

 private:
  std::vector<std::array<Vec3, 3>> triangles_;
};

}  // namespace needlesteer::scene
