#pragma once
#include "core/layers.hpp"
// A learned controller with its out-of-distribution guard (controller.guard): every step the
// network's input is scored against the model file's guard (nn/input_guard.hpp; 1 = the
// calibrated threshold). Above 1 the fallback (obj-constraint by default) commands, for at least
// hold_steps, until the score falls below release; then the network again. The decision is made
// from the step's observation before its mechanics (Controller::needs_prepared_step), so a step
// the network commands is prepared as cheaply as an unguarded one's.
#include <memory>
#include <string>

#include "control/controller.hpp"
#include "control/learned_controller.hpp"

namespace needlesteer::control {

/// Why a model without a guard cannot be guarded, and how to give it one.
std::string guard_missing_text();

/// The hand-over rule alone: scores in, who commands out (tested on scripted scores).
class GuardHysteresis {
 public:
  GuardHysteresis(double release, int hold_steps) : release_(release), hold_(hold_steps) {}
  /// This step's score; returns whether the fallback commands it.
  bool update(double score);
  bool handed_over() const { return active_; }

 private:
  double release_;
  int hold_;
  bool active_ = false;
  int held_ = 0;  // steps the fallback has commanded since it took over
};

class GuardedController final : public Controller {
 public:
  /// `config.guard.enabled`; the model must hold a guard (InputError naming controller.model otherwise).
  GuardedController(const ControllerConfig& config, const ControllerSetup& setup);
  std::string_view name() const override { return network_->name(); }
  Vec6 command(const ControlContext& ctx) override;
  void executed(const Vec6& delta) override;
  bool reads_prepared_step() const override { return true; }
  bool decides_per_step() const override { return true; }
  bool needs_prepared_step(const ControlContext& observed) override;
  std::optional<GuardRecord> guard_record() const override { return record_; }

 private:
  void decide(const ControlContext& ctx);

  std::unique_ptr<LearnedController> network_;
  std::unique_ptr<Controller> fallback_;
  GuardHysteresis hysteresis_;
  std::optional<GuardRecord> record_;
  bool decided_ = false;  // needs_prepared_step decided this step already
};

}  // namespace needlesteer::control
