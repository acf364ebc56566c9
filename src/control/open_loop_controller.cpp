#include "control/open_loop_controller.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"

namespace needlesteer::control {

OpenLoopController::OpenLoopController(const ControllerSetup& setup) {
  const double n = setup.insertion_axis.norm();
  if (!(n > 0.0)) throw InputError("controller", "open-loop: the insertion axis is zero");
  if (!(setup.insertion_speed > 0.0) || !(setup.dt > 0.0))
    throw InputError("controller", "open-loop: insertion speed and dt must be positive");
  increment_.head<3>() = setup.insertion_axis / n * (setup.insertion_speed * setup.dt);
  increment_ = limit_increment(increment_, setup.robot, setup.dt);
}

Vec6 OpenLoopController::command(const ControlContext&) { return increment_; }

}  // namespace needlesteer::control
