#pragma once
#include "core/layers.hpp"
// The open-loop baseline (docs/model.md#controllers): pushes the needle base straight along the initial
// needle axis at the insertion speed, ignoring the objectives. Its command is a fixed
// increment per step, so the commanded pose after k steps is start + k * v * dt * axis whatever
// the robot actually did (a lagging robot catches up; nothing is fed back).
#include "control/controller.hpp"

namespace needlesteer::control {

class OpenLoopController final : public Controller {
 public:
  explicit OpenLoopController(const ControllerSetup& setup);
  std::string_view name() const override { return "open-loop"; }
  Vec6 command(const ControlContext& ctx) override;
  bool reads_prepared_step() const override { return false; }

 private:
  Vec6 increment_ = Vec6::Zero();  // per step: (v dt axis, 0)
};

}  // namespace needlesteer::control
