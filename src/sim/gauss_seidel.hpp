#pragma once
#include "core/layers.hpp"
// Projected Gauss-Seidel by constraint block (paper II; SOFA GenericConstraintSolver): each sweep
// solves every block exactly against the current forces of the others, then projects it onto its
// law (contact: lambda >= 0; friction: the axial force on its bound). Warm-started from the
// forces passed in (the previous step's).
//
// Before the sweeps, an active-set direct stage (on by default) guesses which rows are at their
// law's bound from the warm start (contact open, friction sliding), solves the other rows of
// g = 0 exactly with a dense Cholesky factorization and corrects the guess (up to 60 rounds;
// sliding friction bounds move with the lateral forces, a linear fixed point: out of rounds
// with a consistent set it hands over the point reached rather than the warm start). The
// sweeps then start from that point: when the guess is right they confirm it in one or two
// sweeps. This matters because the shaft points along a needle are strongly coupled through the
// beam (W is ill conditioned, eigenvalues spread over many decades), where plain PGS needs
// thousands of sweeps to reach a tight tolerance. The sweeps stay the authority on the laws:
// a wrong guess only costs iterations.
//
// The set found can also be held (solve_with_set): the rows keep their places (free, or on the
// upper / lower bound) and the rest is one linear solve, with only the sliding bounds' fixed
// point iterated. The forces are then a smooth function of the free gaps, which finite
// differences over a few nearby problems need (iso-constraint's probes): with the sets solved
// each time, probes on either side of a stick/slip switch differentiate across its kink.
#include <Eigen/Core>
#include <vector>

#include "sim/constraint_problem.hpp"

namespace needlesteer::sim {

struct GaussSeidelSettings {
  int max_iterations = 1000;
  /// Stop when max_i |lambda_i change in a sweep| <= tolerance * max(max_i |lambda_i|, force_floor).
  double tolerance = 1e-8;
  double force_floor = 1e-9;  // N: keeps the relative test meaningful when all forces vanish
  bool direct_start = true;   // active-set direct stage before the sweeps (see above)
};

/// Per row: 0 free (g = 0: bilateral, sticking, closed contact), +1 / -1 on the row's upper /
/// lower bound (sliding friction, an open contact is +1 at lambda = 0).
using ActiveSet = std::vector<signed char>;

struct GaussSeidelReport {
  int iterations = 0;
  double residual = 0.0;  // last relative force change (see GaussSeidelSettings::tolerance)
  bool converged = false;
};

/// Reusable scratch (block inverses); keep one per state to avoid allocation per step.
class GaussSeidelSolver {
 public:
  /// Solves `problem` for `lambda` (m, N), which holds the warm start on entry.
  /// Throws NumericalError for a singular block or non-finite forces.
  GaussSeidelReport solve(const ConstraintProblem& problem, Eigen::VectorXd& lambda,
                          const GaussSeidelSettings& settings);

  /// The set `lambda` (a solution of `problem`) is at: friction and bounded rows within 1e-6
  /// (relative) of their bound are on it, contacts with lambda <= 0 are open.
  static void active_set_of(const ConstraintProblem& problem, const Eigen::VectorXd& lambda, ActiveSet& set);

  /// Solves `problem` with `set` held (sized to its rows); `lambda` holds the warm start on entry
  /// (the sliding bounds' first lateral forces). False when the reduced system is singular
  /// (`lambda` then unchanged); out of rounds it hands over the point reached, as the direct stage.
  bool solve_with_set(const ConstraintProblem& problem, Eigen::VectorXd& lambda, const ActiveSet& set);

 private:
  std::vector<Eigen::Matrix3d> block_inverse_;    // inverse of each diagonal block (top-left size x size)
  std::vector<Eigen::Matrix2d> lateral_inverse_;  // friction blocks: inverse of the 2x2 lateral part

  /// The active-set direct stage: improves `lambda` in place; false when it gave up (singular
  /// reduced system, no consistent set within its few rounds), leaving `lambda` as it was.
  bool direct_stage(const ConstraintProblem& problem, Eigen::VectorXd& lambda);
  /// Rounds of the direct stage from `at_bound_` and `trial_`: solve the free rows, then (when
  /// `correct_set`) move rows between the sets where their laws are violated; stops when nothing
  /// moves. 1: settled, 0: out of rounds with the set unchanged in the last one, -1: failed.
  int direct_rounds(const ConstraintProblem& problem, bool correct_set);
  // Direct stage scratch (sized to the rows; no allocation while the size does not grow).
  ActiveSet at_bound_;
  std::vector<int> free_rows_;
  int factored_rows_ = -1;  // rows of the free set `reduced_` holds the factor of (-1: none)
  Eigen::MatrixXd reduced_;
  Eigen::VectorXd rhs_, trial_, gap_;
};

}  // namespace needlesteer::sim
