#include "control/guarded_controller.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"

namespace needlesteer::control {

std::string guard_missing_text() {
  return "holds no guard (controller.guard.enabled needs one): a model trained by this program has one; add one to "
         "an older model with `needlesteer train TRAINING.yaml --guard-for MODEL.nsmodel`";
}

bool GuardHysteresis::update(double score) {
  if (!active_) {
    if (score > 1.0) {  // NaN stays with the network: a non-finite input fails the trial anyway
      active_ = true;
      held_ = 1;
    }
    return active_;
  }
  if (held_ >= hold_ && score < release_) {
    active_ = false;
    held_ = 0;
  } else {
    ++held_;
  }
  return active_;
}

GuardedController::GuardedController(const ControllerConfig& config, const ControllerSetup& setup)
    : hysteresis_(config.guard.release, config.guard.hold_steps) {
  if (!setup.model) throw InputError("controller.model", "controller " + config.kind + " needs a model file");
  if (!setup.model->guard) throw InputError("controller.model", guard_missing_text());
  network_ = std::make_unique<LearnedController>(config.kind, *setup.model, setup);
  ControllerConfig fallback = config;
  fallback.kind = config.guard.fallback;
  fallback.guard.enabled = false;
  fallback_ = make_controller(fallback, setup);
}

void GuardedController::decide(const ControlContext& ctx) {
  const double score = network_->guard_score(ctx);
  record_ = GuardRecord{score, hysteresis_.update(score)};
  decided_ = true;
}

bool GuardedController::needs_prepared_step(const ControlContext& observed) {
  decide(observed);
  return record_->handed_over && fallback_->reads_prepared_step();
}

Vec6 GuardedController::command(const ControlContext& ctx) {
  if (!decided_) decide(ctx);  // the program did not ask first (a labeller, the controller's own model)
  decided_ = false;
  return record_->handed_over ? fallback_->command(ctx) : network_->command(ctx);
}

void GuardedController::executed(const Vec6& delta) {
  network_->executed(delta);
  fallback_->executed(delta);
}

}  // namespace needlesteer::control
