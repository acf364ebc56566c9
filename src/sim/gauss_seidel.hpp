#pragma once
// Projected Gauss-Seidel by constraint block (paper II; SOFA GenericConstraintSolver): each sweep
// solves every block exactly against the current forces of the others, then projects it onto its
// law (contact: lambda >= 0; friction: the axial force on its bound). Warm-started from the
// forces passed in (the previous step's).
#include <Eigen/Core>
#include <vector>

#include "sim/constraint_problem.hpp"

namespace needlesteer {

struct GaussSeidelSettings {
  int max_iterations = 1000;
  /// Stop when max_i |lambda_i change in a sweep| <= tolerance * max(max_i |lambda_i|, force_floor).
  double tolerance = 1e-8;
  double force_floor = 1e-9;  // N: keeps the relative test meaningful when all forces vanish
};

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

 private:
  std::vector<Eigen::Matrix3d> block_inverse_;    // inverse of each diagonal block (top-left size x size)
  std::vector<Eigen::Matrix2d> lateral_inverse_;  // friction blocks: inverse of the 2x2 lateral part
};

}  // namespace needlesteer
