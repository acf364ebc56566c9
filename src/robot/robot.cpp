#include "robot/robot.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"
#include "robot/ideal_robot.hpp"
#include "robot/ur3e_robot.hpp"

namespace needlesteer::robot {

std::unique_ptr<Robot> make_robot(const RobotConfig& config) {
  if (config.kind == "ideal") return std::make_unique<IdealRobot>(config);
  if (config.kind == "ur3e") return std::make_unique<Ur3eRobot>(config);
  throw InputError("robot.kind", "unknown robot kind '" + config.kind + "' (expected ideal or ur3e)");
}

}  // namespace needlesteer::robot
