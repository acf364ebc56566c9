#pragma once
#include "core/layers.hpp"
// Moving a pose towards a goal at bounded translation and rotation speed (the EEF speed limits
// of RobotConfig). Translation and rotation are limited independently; a part within its
// limit lands exactly on the goal's value.
#include "core/pose.hpp"

namespace needlesteer::robot {

/// `from` moved towards `to` by at most max_step_p (m) in translation and max_step_r (rad)
/// in rotation (along the shortest rotation, world frame).
Pose step_towards(const Pose& from, const Pose& to, double max_step_p, double max_step_r);

}  // namespace needlesteer::robot
