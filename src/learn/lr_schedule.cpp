#include "learn/lr_schedule.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace needlesteer::learn {

LrSchedule::LrSchedule(const ScheduleConfig& config, double initial_rate, int epochs)
    : config_(config), initial_(initial_rate), rate_(initial_rate), epochs_(epochs) {}

double LrSchedule::after_epoch(int epoch, double validation_loss) {
  const std::string& kind = config_.kind;
  if (kind == "step") {
    rate_ = initial_ * std::pow(config_.factor, epoch / config_.step_epochs);  // epoch e+1 uses floor(e / step)
  } else if (kind == "plateau") {
    if (!has_best_ || validation_loss < best_) {
      best_ = validation_loss;
      has_best_ = true;
      bad_epochs_ = 0;
    } else if (++bad_epochs_ >= config_.plateau_patience) {
      rate_ = std::max(config_.min_learning_rate, rate_ * config_.factor);
      bad_epochs_ = 0;
    }
  } else if (kind == "cosine") {
    const double progress = std::min(1.0, static_cast<double>(epoch) / epochs_);  // epoch e+1 is e/epochs along
    rate_ = config_.min_learning_rate +
            (initial_ - config_.min_learning_rate) * 0.5 * (1.0 + std::cos(std::numbers::pi * progress));
  }
  return rate_;
}

}  // namespace needlesteer::learn
