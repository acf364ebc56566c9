#pragma once
#include "core/layers.hpp"
// iso-constraint (Ha 2024, the paper's ref. [20]; docs/model.md#controllers): every control step, J (8 x 6)
// of the weighted objectives by central differences over 12 finishes of the prepared step with
// perturbed base poses (eq. 10, control/jacobian_fd.hpp), then the damped least-squares step
//   Delta X = gain * argmin ||E + J Delta X||^2 + damping^2 |S^1/2 Delta X|^2,
// E the mean of the 12 evaluations (T after this step, target one period on; with held probes
// the solved evaluation at the operating point), clamped to the robot's speed limits. Needs the ObjectiveProbe of the
// context.
//
// step_filter f < 1 commands p + f (Delta X - p), p the previous increment: at f = 1 the commands
// oscillate from one period to the next (a chaotic, bounded loop, in which a round-off change of
// the state grows to micrometres within 200 steps); the gel studies set 0.5. probe_set: held
// solves once at the operating point and holds its stick/slip set in the 12 probes
// (docs/results/2026-12-24-iso-round-off.md).
//
// The 12 perturbations are taken about an operating point (IsoConstraintConfig::linearize_at):
// "previous-step" (default) the base moved by this controller's last increment, "current-pose"
// the base held where it is (eq. 10 literally). Held, the needle stops relative to the tissue,
// which is where the shaft's Coulomb friction has its stick-slip kink: the +-delta probes then
// straddle it and J mixes a sliding and a sticking response
// (docs/results/2026-12-15-controller-choices.md).
#include "control/controller.hpp"
#include "control/jacobian_fd.hpp"

namespace needlesteer::control {

class IsoConstraintController final : public Controller {
 public:
  /// InputError for non-positive perturbations or a non-positive period.
  IsoConstraintController(const IsoConstraintConfig& config, const ObjectiveWeights& weights,
                          const ControllerSetup& setup);
  std::string_view name() const override { return "iso-constraint"; }
  /// Throws NumericalError without a probe in the context or for a non-finite Jacobian.
  Vec6 command(const ControlContext& ctx) override;
  /// The next operating point (linearize_at: previous-step) is the increment actually sent.
  void executed(const Vec6& delta) override { previous_ = delta; }

  /// The last step's Jacobian and predicted E (tests, diagnostics).
  const FdJacobian& last_jacobian() const { return last_; }

 private:
  IsoConstraintConfig config_;
  ObjectiveWeights weights_;
  RobotConfig robot_;
  double dt_;
  FdJacobian last_;
  Vec6 previous_ = Vec6::Zero();  // the last increment returned (the next operating point)
};

}  // namespace needlesteer::control
