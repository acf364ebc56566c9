#include "fem/beam_static.hpp"
#include "core/layers.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "fem/beam_forces.hpp"

namespace needlesteer::fem {

BeamStaticResult solve_static(const BeamModel& model, BeamState& state, const Eigen::VectorXd& load,
                              const BeamStaticOptions& opt) {
  NS_CHECK(load.size() == model.dofs(), "static load has the wrong size");
  NS_CHECK(opt.load_steps >= 1 && opt.max_iterations >= 1, "static solver options out of range");
  const int n = model.dofs(), nf = model.free_dofs();
  Eigen::VectorXd f(n), r(nf), dq = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd K(n, n);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(nf);
  BeamStaticResult res;
  // Increments below this are at the roundoff floor of the positions (m) and rotations (rad).
  const double dq_floor = 1e-14 * model.length();
  for (int step = 1; step <= opt.load_steps; ++step) {
    const Eigen::VectorXd fext = (static_cast<double>(step) / opt.load_steps) * load.tail(nf);
    bool done = false;
    for (int it = 0; it < opt.max_iterations && !done; ++it) {
      beam_internal_force(model, state, f);
      r = f.tail(nf) + fext;
      if (!r.allFinite()) throw NumericalError("static beam solve: non-finite residual");
      res.residual = r.norm() / (fext.norm() + f.tail(nf).norm() + 1e-300);
      if (res.residual <= opt.tolerance) {
        done = true;
        break;
      }
      beam_stiffness(model, state, BeamTangent::kConsistent, K);
      lu.compute(K.bottomRightCorner(nf, nf));
      dq.tail(nf) = lu.solve(r);
      if (!dq.allFinite()) throw NumericalError("static beam solve: singular tangent");
      // Keep each Newton update inside the rotation range where the linearization holds.
      double max_rot = 0;
      for (int i = 1; i < model.nodes(); ++i) max_rot = std::max(max_rot, dq.segment<3>(6 * i + 3).norm());
      if (max_rot > 0.5) dq *= 0.5 / max_rot;
      apply_displacement(model, state, dq);
      ++res.iterations;
      if (dq.lpNorm<Eigen::Infinity>() < dq_floor) done = true;
    }
    if (!done) {
      res.converged = false;
      return res;
    }
  }
  beam_internal_force(model, state, f);
  res.residual = (f.tail(nf) + load.tail(nf)).norm() / (load.tail(nf).norm() + f.tail(nf).norm() + 1e-300);
  res.converged = true;
  return res;
}

}  // namespace needlesteer::fem
