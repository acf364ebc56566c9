#pragma once
// Controllers (DESIGN.md 6). Owned by the control layer.
#include <string>

#include "core/config.hpp"

namespace needlesteer {

/// Weights of the objective vector T (eq. 12): E = diag(w) T. T mixes metres and radians, so the
/// angle weights say how many metres one radian is worth.
struct ObjectiveWeights {
  double position = 1.0;  // on e_p (m)
  double theta1 = 5e-3;   // on theta_1 (rad): 1 rad counts like 5 mm of tip error
  double theta2 = 5e-3;   // on theta_2 (rad)
  double rcm = 1.0;       // on e_rcm (m)

  void visit_fields(ConfigVisitor& v) {
    v.quantity("position", position, Dimension::kDimensionless, Bounds::non_negative(),
               {"weight of the tip-to-target error e_p (eq. 6)"});
    v.quantity("theta1", theta1, Dimension::kDimensionless, Bounds::non_negative(),
               {"weight of theta_1, metres per radian (tip direction vs trajectory tangent, eq. 7)", "chosen: 1 rad ~ 5 mm"});
    v.quantity("theta2", theta2, Dimension::kDimensionless, Bounds::non_negative(),
               {"weight of theta_2, metres per radian (base direction vs entry-point vector, eq. 7)", "chosen: 1 rad ~ 5 mm"});
    v.quantity("rcm", rcm, Dimension::kDimensionless, Bounds::non_negative(),
               {"weight of the remote-centre-of-motion error e_rcm"});
  }
};

struct ControllerConfig {
  std::string kind = "open-loop";  // open-loop (the inverse controllers join in a later issue)
  ObjectiveWeights weights;

  void visit_fields(ConfigVisitor& v) {
    v.choice("kind", kind, {"open-loop"},
             {"controller: open-loop pushes the base along the initial needle axis at the target speed"});
    visit_section(v, "weights", weights, {"weights of the objective vector T (eq. 12)"});
  }
};

/// When a trial ends (DESIGN.md 5.4). A trial is done when the tip has been inserted
/// trajectory.length along the path, or when the virtual target has reached the end of the
/// trajectory and `settle_time` has passed since (a controller that lags still ends), or after
/// `max_steps` control steps (0: automatic, twice the steps the target needs plus the settle time).
struct RunConfig {
  double settle_time = 1.0;  // s after the virtual target reached the end of the trajectory
  int max_steps = 0;         // step cap (0: automatic)

  void visit_fields(ConfigVisitor& v) {
    v.quantity("settle_time", settle_time, Dimension::kTime, Bounds::non_negative(),
               {"time the controller gets after the virtual target reached the trajectory's end", "chosen: 1 s"});
    v.integer("max_steps", max_steps, Bounds::at_least(0),
              {"control step cap (0: automatic, twice (length / target_speed + settle_time) / dt)"});
  }
};

struct RecordConfig {
  int every = 1;         // record every N-th control step (the last step is always kept)
  int shape_every = 50;  // needle shape every N-th step (0: never)

  void visit_fields(ConfigVisitor& v) {
    v.integer("every", every, Bounds::at_least(1), {"store every N-th step of the time series (the last is always stored)"});
    v.integer("shape_every", shape_every, Bounds::at_least(0), {"store the needle shape every N-th step (0: never)"});
  }
};

}  // namespace needlesteer
