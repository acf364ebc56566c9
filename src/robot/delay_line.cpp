#include "robot/delay_line.hpp"
#include "core/layers.hpp"

namespace needlesteer::robot {

const Pose& DelayLine::output_at(double t) {
  // Tolerance for times that are sums of periods (1 ns): a command due "now" is delivered.
  constexpr double kEps = 1e-9;
  while (head_ < queue_.size() && queue_[head_].due <= t + kEps) output_ = queue_[head_++].pose;
  if (head_ == queue_.size()) {
    queue_.clear();  // keeps the capacity: no allocation in steady state
    head_ = 0;
  } else if (head_ > 32 && head_ * 2 > queue_.size()) {
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  return output_;
}

}  // namespace needlesteer::robot
