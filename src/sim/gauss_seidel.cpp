#include "sim/gauss_seidel.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace needlesteer {
namespace {

Eigen::Matrix3d invert_block(const Eigen::MatrixXd& W, int r, int n, int block_index) {
  Eigen::Matrix3d inv = Eigen::Matrix3d::Zero();
  bool ok = false;
  if (n == 1) {
    const double d = W(r, r);
    ok = d > 0.0 && std::isfinite(d);
    if (ok) inv(0, 0) = 1.0 / d;
  } else if (n == 2) {
    Eigen::Matrix2d m = W.block<2, 2>(r, r), mi = Eigen::Matrix2d::Zero();
    m.computeInverseWithCheck(mi, ok, 1e-300);
    ok = ok && mi.allFinite();
    inv.topLeftCorner<2, 2>() = mi;
  } else {
    Eigen::Matrix3d m = W.block<3, 3>(r, r), mi = Eigen::Matrix3d::Zero();
    m.computeInverseWithCheck(mi, ok, 1e-300);
    ok = ok && mi.allFinite();
    inv = mi;
  }
  if (!ok) throw NumericalError("constraint solver: singular diagonal block " + std::to_string(block_index));
  return inv;
}

}  // namespace

GaussSeidelReport GaussSeidelSolver::solve(const ConstraintProblem& problem, Eigen::VectorXd& lambda,
                                           const GaussSeidelSettings& settings) {
  const int m = problem.rows();
  const auto& W = problem.W;
  const auto& g_free = problem.g_free;
  NS_CHECK(W.rows() == m && W.cols() == m, "constraint solver: W is not m x m");
  if (lambda.size() != m) lambda = Eigen::VectorXd::Zero(m);
  GaussSeidelReport report;
  if (m == 0) {
    report.converged = true;
    return report;
  }
  if (!g_free.allFinite() || !W.allFinite()) throw NumericalError("constraint solver: non-finite W or free gaps");

  const std::size_t nb = problem.blocks.size();
  block_inverse_.resize(nb);
  lateral_inverse_.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& blk = problem.blocks[b];
    NS_CHECK(blk.size >= 1 && blk.size <= 3 && blk.first_row + blk.size <= m, "constraint solver: bad block");
    NS_CHECK((blk.kind != BlockKind::kContact && blk.kind != BlockKind::kBounded) || blk.size == 1,
             "constraint solver: contact and bounded blocks have 1 row");
    NS_CHECK(blk.kind != BlockKind::kLateralFriction || blk.size == 3, "constraint solver: friction blocks have 3 rows");
    block_inverse_[b] = invert_block(W, blk.first_row, blk.size, static_cast<int>(b));
    if (blk.kind == BlockKind::kLateralFriction)
      lateral_inverse_[b] = invert_block(W, blk.first_row, 2, static_cast<int>(b)).topLeftCorner<2, 2>();
  }

  for (int it = 0; it < settings.max_iterations; ++it) {
    double max_change = 0.0, max_force = 0.0;
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& blk = problem.blocks[b];
      const int r = blk.first_row, n = blk.size;
      // Gaps of this block with the current forces of all blocks.
      Eigen::Vector3d g = Eigen::Vector3d::Zero(), old = Eigen::Vector3d::Zero();
      for (int k = 0; k < n; ++k) {
        g[k] = g_free[r + k] + W.col(r + k).dot(lambda);  // W symmetric: a column is contiguous
        old[k] = lambda[r + k];
      }
      Eigen::Vector3d next = old - block_inverse_[b] * g;  // unconstrained block solution
      switch (blk.kind) {
        case BlockKind::kBilateral:
          break;
        case BlockKind::kContact:
          next[0] = std::max(0.0, next[0]);
          break;
        case BlockKind::kBounded:
          next[0] = std::clamp(next[0], -blk.bound_constant, blk.bound_constant);
          break;
        case BlockKind::kLateralFriction: {
          const double bound = blk.bound_constant + blk.friction_coefficient * next.head<2>().norm();
          if (std::abs(next[2]) > bound) {
            // Sliding: the axial force goes on the bound in the sticking direction and the lateral
            // rows are re-solved with it. The bound depends on the lateral force, so alternate
            // until both agree (a contraction: mu |W_la| / W_ll is small); otherwise a fixed point
            // of the sweep would leave lateral gaps open.
            const double dir = next[2] > 0 ? 1.0 : -1.0;
            double a = dir * bound;
            for (int inner = 0; inner < 20; ++inner) {
              const Eigen::Vector2d g_lat = g.head<2>() + W.block<2, 1>(r, r + 2) * (a - old[2]);
              next.head<2>() = old.head<2>() - lateral_inverse_[b] * g_lat;
              const double a_next = dir * (blk.bound_constant + blk.friction_coefficient * next.head<2>().norm());
              const bool settled = std::abs(a_next - a) <= 1e-15 * std::max(std::abs(a), settings.force_floor);
              a = a_next;
              if (settled) break;
            }
            next[2] = a;
          }
          break;
        }
      }
      for (int k = 0; k < n; ++k) {
        max_change = std::max(max_change, std::abs(next[k] - old[k]));
        max_force = std::max(max_force, std::abs(next[k]));
        lambda[r + k] = next[k];
      }
    }
    if (!std::isfinite(max_change) || !std::isfinite(max_force))
      throw NumericalError("constraint solver: non-finite constraint forces");
    report.iterations = it + 1;
    report.residual = max_change / std::max(max_force, settings.force_floor);
    if (report.residual <= settings.tolerance) {
      report.converged = true;
      break;
    }
  }
  return report;
}

}  // namespace needlesteer
