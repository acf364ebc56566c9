#pragma once
// Which robot moves the needle base and how (DESIGN.md 7, REFERENCES.md: UR3e, FZI).
// Owned by the robot layer.
#include <string>

#include "core/config.hpp"

namespace needlesteer {

struct RobotConfig {
  std::string kind = "ideal";           // ideal | ur3e
  double max_linear_speed = 5e-3;       // m/s (REFERENCES.md: the paper's 0.05 cm/s cannot follow 2 mm/s)
  double max_angular_speed = 0.2;       // rad/s (paper IV.B)

  void visit_fields(ConfigVisitor& v) {
    v.choice("kind", kind, {"ideal", "ur3e"}, {"robot model: ideal (reaches the command within speed limits) or UR3e dynamics"});
    v.quantity("max_linear_speed", max_linear_speed, Dimension::kVelocity, Bounds::positive(),
               {"EEF translation speed limit", "REFERENCES.md: 5 mm/s so a 2 mm/s target can be followed"});
    v.quantity("max_angular_speed", max_angular_speed, Dimension::kAngularVelocity, Bounds::positive(),
               {"EEF rotation speed limit", "paper IV.B: 0.2 rad/s"});
  }
};

}  // namespace needlesteer
