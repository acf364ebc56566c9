#include "fem/tissue_static.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "fem/sparse_solver.hpp"
#include "fem/tissue_forces.hpp"

namespace needlesteer::fem {

TissueStaticResult solve_static(const TissueModel& model, TissueState& state, const Eigen::VectorXd& f_ext,
                                const TissueStaticOptions& options) {
  NS_CHECK(f_ext.size() == model.num_dofs(), "solve_static: f_ext size != 3n");
  const auto& fixed = model.fixed_nodes();
  for (std::size_t k = 0; k < fixed.size(); ++k)
    state.x.segment<3>(3 * fixed[k]) = state.fixed_target.segment<3>(3 * k);
  TissueStaticResult result;
  const int nf = model.num_free_dofs();
  if (nf == 0) {
    update_rotations(model, state.x, state.rotations);
    result.converged = true;
    return result;
  }
  SparseMatrix K = model.free_pattern().make_matrix();
  SparseSolver solver(sparse_backend_from_name(options.backend, nf));
  solver.analyze(K);
  Eigen::VectorXd f(model.num_dofs()), r(nf), dx(nf), ext(nf), step = Eigen::VectorXd::Zero(model.num_dofs());
  model.gather_free(f_ext, ext);
  const double scale = ext.norm() > 0 ? ext.norm() : 1.0;
  double floor = 0.0;  // N: the residual's round-off floor (set at the first iterate)
  for (int it = 0; it <= options.max_iterations; ++it) {
    update_rotations(model, state.x, state.rotations);
    internal_force(model, state.x, state.rotations, f);
    f += f_ext;
    model.gather_free(f, r);
    result.residual = r.norm();
    result.iterations = it;
    if (!(result.residual == result.residual)) throw NumericalError("static solve: non-finite residual");
    if (it == 0) {
      assemble_free_system(model, state.rotations, 0.0, 1.0, K);
      // The internal forces are sums of element terms computed from absolute positions, so the
      // residual cannot fall below about eps x stiffness x coordinate size per DOF, whatever the
      // load: a tolerance relative to |f_ext| alone is under that floor for small loads (0.01 N
      // on the default gel: floor 1.8e-13 N, tolerance 1.45e-13 N) and never met.
      const double k_max = Eigen::VectorXd(K.diagonal()).cwiseAbs().maxCoeff();
      const double size = state.x.cwiseAbs().maxCoeff();
      floor = 10.0 * std::numeric_limits<double>::epsilon() * std::sqrt(static_cast<double>(nf)) * k_max * size;
    }
    if (result.residual <= std::max(options.tolerance * scale, floor)) {
      result.converged = true;
      return result;
    }
    if (it == options.max_iterations) break;
    if (it > 0) assemble_free_system(model, state.rotations, 0.0, 1.0, K);  // the first was assembled above
    solver.factorize(K);
    solver.solve(r, dx);
    model.scatter_free(dx, step);
    state.x += step;
  }
  return result;
}

}  // namespace needlesteer::fem
