#include "mesh/tet_locator.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace needlesteer::mesh {

Eigen::VectorXd flatten_positions(const std::vector<Vec3>& nodes) {
  Eigen::VectorXd x(3 * nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) x.segment<3>(3 * i) = nodes[i];
  return x;
}

Vec3 TetLocation::point(const std::vector<Tet>& tets, const Eigen::VectorXd& x) const {
  Vec3 p = Vec3::Zero();
  for (int a = 0; a < 4; ++a) p += bary[a] * x.segment<3>(3 * tets[tet][a]);
  return p;
}

Eigen::Vector4d barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Mat3 D;
  D << b - a, c - a, d - a;
  const Vec3 w = D.inverse() * (p - a);
  return {1.0 - w.sum(), w.x(), w.y(), w.z()};
}

namespace {

// Closest point of triangle (a, b, c) to p as barycentric weights (Ericson, Real-Time
// Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

}  // namespace

TetLocator::TetLocator(const TetMesh& mesh) : TetLocator(mesh, flatten_positions(mesh.nodes)) {}

TetLocator::TetLocator(const TetMesh& mesh, const Eigen::VectorXd& positions)
    : tets_(&mesh.tets), positions_(positions) {
  NS_CHECK(positions_.size() == 3 * mesh.num_nodes(), "TetLocator: positions size != 3 * nodes");
  NS_CHECK(!mesh.tets.empty(), "TetLocator: empty mesh");
  const int n = mesh.num_nodes();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(position(i));
    hi = hi.cwiseMax(position(i));
  }
  const Vec3 extent = (hi - lo).cwiseMax(1e-12);
  // About one tet per cell: cells of edge (volume / tets)^(1/3).
  const double h = std::cbrt(extent.prod() / mesh.num_tets());
  for (int a = 0; a < 3; ++a) dims_[a] = std::clamp(static_cast<int>(std::ceil(extent[a] / h)), 1, 256);
  lo_ = lo;
  cell_size_ = extent.cwiseQuotient(Vec3(dims_[0], dims_[1], dims_[2]));

  // Two passes (count, fill) into a CSR list of tets per cell overlapping the tet's box.
  const int num_cells = dims_[0] * dims_[1] * dims_[2];
  cell_start_.assign(num_cells + 1, 0);
  auto for_cells = [&](int e, auto&& fn) {
    Vec3 tlo = position((*tets_)[e][0]), thi = tlo;
    for (int a = 1; a < 4; ++a) {
      tlo = tlo.cwiseMin(position((*tets_)[e][a]));
      thi = thi.cwiseMax(position((*tets_)[e][a]));
    }
    const auto c0 = cell_of(tlo), c1 = cell_of(thi);
    for (int iz = c0[2]; iz <= c1[2]; ++iz)
      for (int iy = c0[1]; iy <= c1[1]; ++iy)
        for (int ix = c0[0]; ix <= c1[0]; ++ix) fn(cell_index(ix, iy, iz));
  };
  for (int e = 0; e < mesh.num_tets(); ++e) for_cells(e, [&](int c) { ++cell_start_[c + 1]; });
  for (int c = 0; c < num_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  items_.resize(cell_start_[num_cells]);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int e = 0; e < mesh.num_tets(); ++e) for_cells(e, [&](int c) { items_[fill[c]++] = e; });
}

std::array<int, 3> TetLocator::cell_of(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const double t = std::floor((p[a] - lo_[a]) / cell_size_[a]);
    c[a] = static_cast<int>(std::clamp(t, 0.0, static_cast<double>(dims_[a] - 1)));
  }
  return c;
}

std::optional<TetLocation> TetLocator::locate(const Vec3& p, double tol) const {
  if (!p.allFinite()) return std::nullopt;
  const auto c = cell_of(p);
  const int cell = cell_index(c[0], c[1], c[2]);
  TetLocation best;
  double best_min = -std::numeric_limits<double>::infinity();
  for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    const int e = items_[k];
    const Tet& t = (*tets_)[e];
    const Eigen::Vector4d w = barycentric(p, position(t[0]), position(t[1]), position(t[2]), position(t[3]));
    const double m = w.minCoeff();
    if (m > best_min) {  // most interior candidate wins (deterministic on shared faces)
      best_min = m;
      best = {e, w};
    }
  }
  if (best.tet < 0 || best_min < -tol) return std::nullopt;
  return best;
}

TetLocation TetLocator::locate_nearest(const Vec3& p) const {
  if (auto inside = locate(p)) return *inside;
  TetLocation best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int e = 0; e < static_cast<int>(tets_->size()); ++e) {
    const Tet& t = (*tets_)[e];
    // Outside the tet, its closest point lies on one of its 4 faces.
    static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (const auto& f : kFace) {
      const Eigen::Vector3d wt = closest_on_triangle(p, position(t[f[0]]), position(t[f[1]]), position(t[f[2]]));
      Eigen::Vector4d w = Eigen::Vector4d::Zero();
      for (int k = 0; k < 3; ++k) w[f[k]] = wt[k];
      Vec3 q = Vec3::Zero();
      for (int a = 0; a < 4; ++a) q += w[a] * position(t[a]);
      const double d = (q - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = {e, w};
      }
    }
  }
  return best;
}

}  // namespace needlesteer::mesh
