#pragma once
#include "core/layers.hpp"
// The constraint problem of one step in constraint space (paper eq. 3):
//   g = g_free + W lambda,
// where lambda (m) are the constraint forces (N), W (m x m) the Delassus operator at position
// level (m/N: with implicit Euler a force lambda moves the bodies by h^2 A^-1 H^T lambda), and g
// (m) the constraint gaps after correction (m). Rows are grouped in blocks, one per constraint
// point; each block kind says which complementarity law its rows obey.
#include <Eigen/Core>
#include <vector>

namespace needlesteer::sim {

enum class BlockKind {
  /// 1-3 rows, g = 0 (lateral rows of a shaft or tip point, viscous axial rows).
  kBilateral,
  /// 1 row: unilateral contact, g >= 0, lambda >= 0, g lambda = 0.
  kContact,
  /// 3 rows: rows 0-1 bilateral (lateral), row 2 axial with a friction law:
  /// |lambda_2| <= bound_constant + friction_coefficient * |(lambda_0, lambda_1)|; sticks
  /// (g_2 = 0) inside the bound, slides (lambda_2 on the bound, opposing g_2) otherwise.
  kLateralFriction,
  /// 1 row: |lambda| <= bound_constant; sticks (g = 0) inside the bound, slides on it otherwise
  /// (the tip's axial cutting resistance when it has no lateral rows).
  kBounded,
};

struct ConstraintBlock {
  BlockKind kind = BlockKind::kBilateral;
  int first_row = 0;
  int size = 1;                       // rows in the block (1, 2 or 3)
  double bound_constant = 0.0;        // N: constant part of the axial force bound (cutting force)
  double friction_coefficient = 0.0;  // -: Coulomb mu on the lateral force magnitude
};

struct ConstraintProblem {
  Eigen::MatrixXd W;       // (m x m) m/N, symmetric positive semi-definite
  Eigen::VectorXd g_free;  // (m) m: gaps of the free motion
  std::vector<ConstraintBlock> blocks;

  int rows() const { return static_cast<int>(g_free.size()); }
  /// Empties the problem keeping capacity (no allocation when the size does not grow).
  void resize(int m);
};

}  // namespace needlesteer::sim
