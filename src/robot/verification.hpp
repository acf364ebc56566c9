#pragma once
#include "core/layers.hpp"
// Robot verification cases for `needlesteer verify` (and the ctest label "verification"):
// UR3e forward kinematics against values derived by hand from the DH table, the Jacobian
// against finite differences of FK, IK round trips, the latency delay and the ideal robot's
// speed limit.
#include "core/verification.hpp"

namespace needlesteer::robot {

VerificationTable verify_robot();

}  // namespace needlesteer::robot
