#include "control/iso_constraint_controller.hpp"
#include "core/layers.hpp"

#include "control/damped_least_squares.hpp"
#include "core/error.hpp"

namespace needlesteer::control {

IsoConstraintController::IsoConstraintController(const IsoConstraintConfig& config, const ObjectiveWeights& weights,
                                                 const ControllerSetup& setup)
    : config_(config), weights_(weights), robot_(setup.robot), dt_(setup.dt) {
  if (!(config.translation_step > 0.0) || !(config.rotation_step > 0.0))
    throw InputError("controller.iso", "translation_step and rotation_step must be positive");
  if (!(config.step_filter > 0.0 && config.step_filter <= 1.0))
    throw InputError("controller.iso.step_filter", "must be in (0, 1]");
  if (!(dt_ > 0.0)) throw InputError("controller", "iso-constraint: the control period must be positive");
}

Vec6 IsoConstraintController::command(const ControlContext& ctx) {
  if (!ctx.probe) throw NumericalError("iso-constraint: the trial program offers no objective probe");
  // The operating point: where the base goes if it repeats its last increment (or stays).
  const Vec6 p = config_.linearize_at == LinearizeAt::kPreviousStep ? previous_ : Vec6::Zero();
  last_ = central_difference_jacobian(*ctx.probe, ctx.eef.moved_by(p), config_.translation_step, config_.rotation_step,
                                      weights_, config_.probe_set);
  // E(Delta) ~ E(p) + J (Delta - p): the least-squares step is for the whole increment Delta,
  // so the speed limits bound what is commanded.
  const Vec8 e = last_.center - last_.J * p;
  const Vec6 ls = config_.solve.gain * inverse_step(last_.J, e, config_.solve, robot_, dt_, ctx.eef.R.col(0));
  const Vec6 step = previous_ + config_.step_filter * (ls - previous_);
  previous_ = limit_increment(step, robot_, dt_);
  return previous_;
}

}  // namespace needlesteer::control
