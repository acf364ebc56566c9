#include "control/controller.hpp"
#include "core/layers.hpp"

#include "control/guarded_controller.hpp"
#include "control/iso_constraint_controller.hpp"
#include "control/learned_controller.hpp"
#include "control/obj_constraint_controller.hpp"
#include "control/open_loop_controller.hpp"
#include "core/error.hpp"

namespace needlesteer::control {

Vec6 limit_increment(const Vec6& delta, const RobotConfig& robot, double dt) {
  Vec6 out = delta;
  const double max_lin = robot.max_linear_speed * dt, max_ang = robot.max_angular_speed * dt;
  const double lin = out.head<3>().norm(), ang = out.tail<3>().norm();
  if (lin > max_lin) out.head<3>() *= max_lin / lin;
  if (ang > max_ang) out.tail<3>() *= max_ang / ang;
  return out;
}

std::unique_ptr<Controller> make_controller(const ControllerConfig& config, const ControllerSetup& setup) {
  if (config.kind == "open-loop") return std::make_unique<OpenLoopController>(setup);
  if (config.kind == "iso-constraint")
    return std::make_unique<IsoConstraintController>(config.iso, config.weights, setup);
  if (config.kind == "obj-constraint")
    return std::make_unique<ObjConstraintController>(config.obj, config.weights, setup);
  if (config.kind == "fcn" || config.kind == "rfcn") {
    if (!setup.model) throw InputError("controller.model", "controller " + config.kind + " needs a model file");
    if (config.guard.enabled) return std::make_unique<GuardedController>(config, setup);
    return std::make_unique<LearnedController>(config.kind, *setup.model, setup);
  }
  throw InputError("controller.kind", "unknown controller '" + config.kind +
                                          "' (known: open-loop, obj-constraint, iso-constraint, fcn, rfcn)");
}

}  // namespace needlesteer::control
