#include "robot/tracking.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "core/error.hpp"

namespace needlesteer::robot {

TrackingStats track_reference(Robot& robot, const PoseReference& reference, double duration, double dt, double settle,
                              std::uint64_t seed, double max_lag, double lag_step) {
  NS_CHECK(dt > 0 && duration > settle && lag_step > 0, "tracking window");
  robot.reset(reference(0.0), seed);
  const int n = static_cast<int>(std::lround(duration / dt));
  std::vector<double> times;
  std::vector<Vec3> actual;
  times.reserve(n);
  actual.reserve(n);
  for (int k = 0; k < n; ++k) {
    robot.command(reference(k * dt), k * dt);
    robot.advance(dt);
    times.push_back((k + 1) * dt);
    actual.push_back(robot.actual_pose().p);
  }
  auto rms_at_shift = [&](double tau, double* max_err) {
    double sum = 0.0, mx = 0.0;
    int m = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (times[i] < settle) continue;
      const double e = (actual[i] - reference(times[i] - tau).p).norm();
      sum += e * e;
      mx = std::max(mx, e);
      ++m;
    }
    if (max_err) *max_err = mx;
    return std::sqrt(sum / std::max(m, 1));
  };
  TrackingStats s;
  s.rms_error = rms_at_shift(0.0, &s.max_error);
  s.final_error = (actual.back() - reference(times.back()).p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (double tau = 0.0; tau <= max_lag + 1e-12; tau += lag_step) {
    const double r = rms_at_shift(tau, nullptr);
    if (r < best) {
      best = r;
      s.lag = tau;
    }
  }
  s.rms_after_lag = best;
  return s;
}

}  // namespace needlesteer::robot
