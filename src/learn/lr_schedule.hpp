#pragma once
#include "core/layers.hpp"
// The learning rate per epoch (optimizer.schedule): none, step, plateau (on the validation
// loss, like PyTorch's ReduceLROnPlateau with threshold 0) or cosine (half a cosine over the
// epochs, like CosineAnnealingLR with T_max = epochs).
#include "learn/training_config.hpp"

namespace needlesteer::learn {

class LrSchedule {
 public:
  LrSchedule(const ScheduleConfig& config, double initial_rate, int epochs);
  /// The rate of the coming epoch.
  double rate() const { return rate_; }
  /// Call after epoch `epoch` (1-based) with its validation loss; returns the next epoch's rate.
  double after_epoch(int epoch, double validation_loss);

 private:
  ScheduleConfig config_;
  double initial_, rate_;
  int epochs_;
  double best_ = 0.0;
  bool has_best_ = false;
  int bad_epochs_ = 0;
};

}  // namespace needlesteer::learn
