#pragma once
#include "core/layers.hpp"
// Quasi-static equilibrium of a tissue body: Newton on f(x) + f_ext = 0 with the co-rotational
// tangent, K(x) dx = f_ext + f(x), fixed nodes held at their targets. For verification cases
// and initial sag under gravity.
#include <Eigen/Core>
#include <string>

#include "fem/tissue_model.hpp"
#include "fem/tissue_state.hpp"

namespace needlesteer::fem {

struct TissueStaticOptions {
  int max_iterations = 50;
  double tolerance = 1e-10;  // |residual| on the free DOFs relative to |f_ext| (or absolute N when f_ext = 0)
  std::string backend = "eigen-ldlt";
};

struct TissueStaticResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0;  // final free-DOF residual norm (N)
};

/// Solves from state.x (fixed nodes first moved to state.fixed_target); updates x, rotations.
/// f_ext: (3n) N. NumericalError on an inverted element or a failed factorization.
TissueStaticResult solve_static(const TissueModel& model, TissueState& state, const Eigen::VectorXd& f_ext,
                                const TissueStaticOptions& options = {});

}  // namespace needlesteer::fem
