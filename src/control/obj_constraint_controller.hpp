#pragma once
#include "core/layers.hpp"
// obj-constraint (Baksic 2020, the paper's ref. [19]; docs/model.md#controllers): the objectives become
// linearized "virtual objective" rows of this step's constraint problem, the 6 EEF DOFs its
// extra unknowns (actuators), and one solve in constraint space gives the command; no finite
// differences, no extra FE step.
//
// From the prepared step (Simulator::linearize): needle increments dq = dq0 + Qd u + Ql lambda
// and gaps g = g0 + B u + W lambda. The PGS law of each block is frozen at the warm start (the
// previous step's forces): bilateral and sticking rows are equalities g_a = 0; a friction or
// cutting row on its bound keeps its force; an open contact keeps 0. Eliminating the equality
// forces (a small dense W_aa solve) makes dq, and so the objective rows, affine in u:
//   e_p    : w_p (q_target - q_tip - dx_tip)                               3 rows
//   theta_1: w_1 B_o^T (t + r_tip x t)      (t's part normal to the tangent o) 2 rows
//   theta_2: w_2 B_e^T (n + r_base x n - e(base))  (base axis vs entry vector)  2 rows
//   e_rcm  : f(e) + f'(e) (-P_t dc), e = entry - c   (c: closest shaft point, P_t normal to the
//            shaft; f = weighted_rcm, the weight growing with the push)              3 rows
// (the angles as their 2 small-angle components, which are smooth at 0 where arccos is not).
// Delta X = gain * argmin ||e(u)||^2 + damping^2 |S^1/2 u|^2, then the speed limits. The
// references (target, tangent, entry point) are taken at t + dt on the current tissue and held
// fixed over the step: the linearization ignores how the tissue carries them.
#include <vector>

#include <Eigen/Core>

#include "control/controller.hpp"

namespace needlesteer::control {

class ObjConstraintController final : public Controller {
 public:
  ObjConstraintController(const ObjConstraintConfig& config, const ObjectiveWeights& weights,
                          const ControllerSetup& setup);
  std::string_view name() const override { return "obj-constraint"; }
  /// Throws NumericalError without the prepared simulator in the context.
  Vec6 command(const ControlContext& ctx) override;

  /// The last step's objective rows: e(u) = rows_value + rows_jacobian u (10, 10 x 6).
  const Eigen::VectorXd& rows_value() const { return value_; }
  const Eigen::MatrixXd& rows_jacobian() const { return jac_; }

 private:
  /// S (10 x 6 n) and e0 (10): the objective rows as an affine map of the needle increments.
  void objective_rows(const ControlContext& ctx);

  ObjConstraintConfig config_;
  ObjectiveWeights weights_;
  RobotConfig robot_;
  double dt_;
  // Scratch, reused step to step.
  StepLinearization lin_;
  std::vector<int> active_;
  Eigen::VectorXd lam0_, e0_, value_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> L_, dq_u_;
  Eigen::MatrixXd S_, jac_;
};

}  // namespace needlesteer::control
