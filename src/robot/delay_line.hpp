#pragma once
#include "core/layers.hpp"
// Command latency as a delay line: a pose issued at time t becomes visible at t + latency
// (ROS 2 transport + controller). Zero-order hold: the output is the latest delivered pose.
#include <cstddef>
#include <vector>

#include "core/pose.hpp"

namespace needlesteer::robot {

class DelayLine {
 public:
  explicit DelayLine(double latency = 0.0) : latency_(latency) { queue_.reserve(64); }

  /// Drops everything in flight; `initial` is the output until the first delivery.
  void reset(const Pose& initial) {
    queue_.clear();
    head_ = 0;
    output_ = initial;
  }
  /// A pose issued at time t (s); delivered at t + latency.
  void push(const Pose& pose, double t) { queue_.push_back({t + latency_, pose}); }
  /// Delivers every pose due at or before time t and returns the latest delivered one.
  const Pose& output_at(double t);
  const Pose& output() const { return output_; }
  double latency() const { return latency_; }
  std::size_t in_flight() const { return queue_.size() - head_; }

 private:
  struct Entry {
    double due;  // s
    Pose pose;
  };
  double latency_;
  std::vector<Entry> queue_;  // entries [head_, size) are in flight, in issue order
  std::size_t head_ = 0;
  Pose output_;
};

}  // namespace needlesteer::robot
