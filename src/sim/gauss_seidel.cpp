#include "sim/gauss_seidel.hpp"
#include "core/layers.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace needlesteer::sim {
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

/// In-place Cholesky of the leading n x n block of `a` (lower triangle); false when a pivot is not
/// clearly positive (relative to the largest diagonal entry): the reduced system is singular.
bool cholesky_in_place(Eigen::MatrixXd& a, int n) {
  double max_diag = 0.0;
  for (int i = 0; i < n; ++i) max_diag = std::max(max_diag, a(i, i));
  const double floor = 1e-13 * max_diag;
  for (int j = 0; j < n; ++j) {
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
    if (!(d > floor)) return false;
    d = std::sqrt(d);
    a(j, j) = d;
    for (int i = j + 1; i < n; ++i) {
      double v = a(i, j);
      for (int k = 0; k < j; ++k) v -= a(i, k) * a(j, k);
      a(i, j) = v / d;
    }
  }
  return true;
}

/// Solves L L^T x = b in place (L: the leading n x n lower triangle of `l`).
void cholesky_solve(const Eigen::MatrixXd& l, int n, Eigen::VectorXd& b) {
  for (int i = 0; i < n; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= l(i, k) * b[k];
    b[i] = v / l(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {
    double v = b[i];
    for (int k = i + 1; k < n; ++k) v -= l(k, i) * b[k];
    b[i] = v / l(i, i);
  }
}

/// The row whose law a block's set place is about (-1: a bilateral block, always free).
int law_row(const ConstraintBlock& blk) {
  return blk.kind == BlockKind::kLateralFriction ? blk.first_row + 2
         : blk.kind == BlockKind::kBilateral     ? -1
                                                 : blk.first_row;
}

/// The law row's bound (N) given the lateral forces in `lambda`.
double bound_of(const ConstraintBlock& blk, const Eigen::VectorXd& lambda) {
  if (blk.kind == BlockKind::kContact) return 0.0;
  if (blk.kind == BlockKind::kBounded) return blk.bound_constant;
  return blk.bound_constant + blk.friction_coefficient * lambda.segment<2>(blk.first_row).norm();
}

}  // namespace

void GaussSeidelSolver::active_set_of(const ConstraintProblem& problem, const Eigen::VectorXd& lambda, ActiveSet& set) {
  const int m = problem.rows();
  NS_CHECK(lambda.size() == m, "active_set_of: forces and problem differ in size");
  set.assign(static_cast<std::size_t>(m), 0);
  for (const auto& blk : problem.blocks) {
    const int r = law_row(blk);
    if (r < 0) continue;
    if (blk.kind == BlockKind::kContact) {
      set[r] = lambda[r] <= 0.0 ? 1 : 0;
    } else {
      const double b = bound_of(blk, lambda);
      if (std::abs(lambda[r]) >= b * (1.0 - 1e-6)) set[r] = lambda[r] >= 0.0 ? 1 : -1;
    }
  }
}

int GaussSeidelSolver::direct_rounds(const ConstraintProblem& problem, bool correct_set) {
  const int m = problem.rows();
  const auto& W = problem.W;
  if (reduced_.rows() < m) {
    reduced_.resize(m, m);
    rhs_.resize(m);
  }
  constexpr int kRounds = 60;
  bool set_changed = true;  // the last round moved a row between the sets (or none ran yet)
  for (int round = 0; round < kRounds; ++round) {
    // Rows on a bound take its value (friction bounds from the current lateral forces).
    for (const auto& blk : problem.blocks) {
      const int r = law_row(blk);
      if (r >= 0 && at_bound_[r] != 0) trial_[r] = at_bound_[r] * bound_of(blk, trial_);
    }
    // The free rows solve W_ff lambda_f = -(g_free + W_fb lambda_b)_f; the factor of W_ff is
    // kept while the set stays (the same matrix, so the same factor bit for bit).
    if (set_changed) {
      free_rows_.clear();
      for (int i = 0; i < m; ++i)
        if (at_bound_[i] == 0) free_rows_.push_back(i);
    }
    const int nf = static_cast<int>(free_rows_.size());
    for (int i : free_rows_) trial_[i] = 0.0;
    for (int a = 0; a < nf; ++a) rhs_[a] = -(problem.g_free[free_rows_[a]] + W.col(free_rows_[a]).dot(trial_));
    if (set_changed) {
      for (int a = 0; a < nf; ++a)
        for (int b = 0; b <= a; ++b) reduced_(a, b) = W(free_rows_[a], free_rows_[b]);
      if (!cholesky_in_place(reduced_, nf)) return -1;
    }
    cholesky_solve(reduced_, nf, rhs_);
    for (int a = 0; a < nf; ++a) trial_[free_rows_[a]] = rhs_[a];
    // Check the laws; move rows between the sets where they are violated (when correcting).
    bool settled = true;
    set_changed = false;
    for (const auto& blk : problem.blocks) {
      const int r = law_row(blk);
      if (r < 0) continue;
      const double b = bound_of(blk, trial_);
      if (at_bound_[r] == 0) {
        if (correct_set && (blk.kind == BlockKind::kContact ? trial_[r] < 0.0 : std::abs(trial_[r]) > b)) {
          at_bound_[r] = blk.kind == BlockKind::kContact || trial_[r] >= 0.0 ? 1 : -1;
          settled = false;
          set_changed = true;
        }
      } else {
        const double g = problem.g_free[r] + W.col(r).dot(trial_);
        // Contact: open (g >= 0). Friction on a bound: it opposes the slip (lambda g <= 0).
        const bool consistent = blk.kind == BlockKind::kContact ? g >= 0.0 : at_bound_[r] * g <= 0.0;
        if (correct_set && !consistent) {
          at_bound_[r] = 0;
          settled = false;
          set_changed = true;
        } else if (blk.kind == BlockKind::kLateralFriction &&
                   std::abs(trial_[r] - at_bound_[r] * b) > 1e-11 * std::max(b, 1e-9)) {
          settled = false;  // the bound moved with the lateral forces: another round
        }
      }
    }
    if (settled) return trial_.allFinite() ? 1 : -1;
  }
  return !set_changed && trial_.allFinite() ? 0 : -1;
}

bool GaussSeidelSolver::direct_stage(const ConstraintProblem& problem, Eigen::VectorXd& lambda) {
  trial_ = lambda;
  // Initial guess from the warm start: rows on (or beyond) their bound stay there.
  active_set_of(problem, trial_, at_bound_);
  // Out of rounds with a consistent set, only the sliding bounds still moving: their fixed
  // point (bound = c + mu |lateral|) converges linearly, at a rate set by mu and the lateral
  // coupling, and deep in the gel it can need more rounds than these. The point reached is far
  // closer than the warm start (from which the sweeps crawl for their whole cap): hand it over.
  if (direct_rounds(problem, true) < 0) return false;
  lambda = trial_;
  return true;
}

bool GaussSeidelSolver::solve_with_set(const ConstraintProblem& problem, Eigen::VectorXd& lambda,
                                       const ActiveSet& set) {
  const int m = problem.rows();
  NS_CHECK(static_cast<int>(set.size()) == m && lambda.size() == m,
           "solve_with_set: the set, the forces and the problem differ in size");
  if (m == 0) return true;
  if (!problem.g_free.allFinite() || !problem.W.allFinite()) return false;
  trial_ = lambda;
  at_bound_ = set;
  // Out of rounds the point reached is still a smooth function of the gaps (the set is held).
  if (direct_rounds(problem, false) < 0) return false;
  lambda = trial_;
  return true;
}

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
    NS_CHECK(blk.kind != BlockKind::kLateralFriction || blk.size == 3,
             "constraint solver: friction blocks have 3 rows");
    block_inverse_[b] = invert_block(W, blk.first_row, blk.size, static_cast<int>(b));
    if (blk.kind == BlockKind::kLateralFriction)
      lateral_inverse_[b] = invert_block(W, blk.first_row, 2, static_cast<int>(b)).topLeftCorner<2, 2>();
  }

  if (settings.direct_start) direct_stage(problem, lambda);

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
        case BlockKind::kBilateral: break;
        case BlockKind::kContact: next[0] = std::max(0.0, next[0]); break;
        case BlockKind::kBounded: next[0] = std::clamp(next[0], -blk.bound_constant, blk.bound_constant); break;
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

}  // namespace needlesteer::sim
