#pragma once
// Controllers (DESIGN.md 6). Owned by the control layer.
#include <string>

#include "core/config.hpp"

namespace needlesteer {

struct ControllerConfig {
  std::string kind = "open-loop";  // open-loop | obj-constraint | iso-constraint

  void visit_fields(ConfigVisitor& v) {
    v.choice("kind", kind, {"open-loop"},
             {"controller: open-loop pushes the base along the initial needle axis at the target speed"});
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
