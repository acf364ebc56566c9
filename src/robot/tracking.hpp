#pragma once
#include "core/layers.hpp"
// Tracking of a reference EEF motion by a robot: the numbers the bench and the tests report
// (issue 4: lag and error for a 2 mm/s insertion and a 12 mm / 4 s respiration-like motion).
#include <functional>

#include "core/pose.hpp"
#include "robot/robot.hpp"

namespace needlesteer::robot {

/// Reference EEF pose (sim frame) as a function of time (s).
using PoseReference = std::function<Pose(double t)>;

struct TrackingStats {
  double lag = 0.0;            // s: time shift tau minimising the rms of |p(t) - p_ref(t - tau)|
  double rms_error = 0.0;      // m: rms of |p(t) - p_ref(t)| over the evaluated window
  double max_error = 0.0;      // m: largest |p(t) - p_ref(t)| over the window
  double final_error = 0.0;    // m: |p - p_ref| at the end
  double rms_after_lag = 0.0;  // m: rms of |p(t) - p_ref(t - lag)| (what remains once the lag is removed)
};

/// Resets `robot` at reference(0) with `seed`, then each control period dt commands
/// reference(t_k) and advances to t_{k+1}; errors compare the actual position at t_{k+1} with
/// reference(t_{k+1}). Statistics use t >= settle (s) only. The lag is searched on a grid of
/// lag_step (s) up to max_lag (s).
TrackingStats track_reference(Robot& robot, const PoseReference& reference, double duration, double dt, double settle,
                              std::uint64_t seed = 1, double max_lag = 1.0, double lag_step = 1e-3);

}  // namespace needlesteer::robot
