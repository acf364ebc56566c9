#pragma once
#include "core/layers.hpp"
// Static equilibrium of the needle with its base clamped, for verification and for setting up
// pre-bent needles: Newton with the consistent tangent, load stepping, convergence checks.
#include <Eigen/Core>

#include "fem/beam_model.hpp"
#include "fem/beam_state.hpp"

namespace needlesteer::fem {

struct BeamStaticOptions {
  int load_steps = 10;       // the load is applied in equal fractions
  int max_iterations = 50;   // Newton iterations per load step
  double tolerance = 1e-10;  // on |residual| / (|load| + |f_int| + tiny) per load step
};

struct BeamStaticResult {
  bool converged = false;
  int iterations = 0;   // Newton iterations over all load steps
  double residual = 0;  // final relative residual
};

/// Solves f_int(q) + load = 0 for the free nodes, starting from `state` (modified in place).
/// `load` (6n): fixed-direction nodal forces (N) and moments (N m), world frame; the base
/// entries are ignored. Throws NumericalError on a non-finite state or a singular tangent.
BeamStaticResult solve_static(const BeamModel& model, BeamState& state, const Eigen::VectorXd& load,
                              const BeamStaticOptions& options = {});

}  // namespace needlesteer::fem
