#include "scene/boundary_motion.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace needlesteer::scene {

BoundaryMotion::BoundaryMotion(const MotionConfig& c) {
  if (c.waveform == "none") kind_ = Kind::kNone;
  else if (c.waveform == "sine") kind_ = Kind::kSine;
  else if (c.waveform == "lujan") kind_ = Kind::kLujan;
  else throw InputError("tissue.motion.waveform", "unknown waveform '" + c.waveform + "' (none, sine, lujan)");
  if (!(c.period > 0.0)) throw InputError("tissue.motion.period", "must be positive");
  if (!(c.amplitude >= 0.0)) throw InputError("tissue.motion.amplitude", "must be non-negative");
  const bool per_axis = c.axis_amplitudes.norm() > 0.0;
  if (!c.axis_amplitudes.allFinite()) throw InputError("tissue.motion.axis_amplitudes", "must be finite");
  if (kind_ != Kind::kNone && !per_axis && !(c.direction.norm() > 0.0))
    throw InputError("tissue.motion.direction", "must be a non-zero vector");
  if (c.lujan_exponent < 1) throw InputError("tissue.motion.lujan_exponent", "must be >= 1");
  if (per_axis) amplitude_ = c.axis_amplitudes;
  else if (c.direction.norm() > 0.0) amplitude_ = c.amplitude * c.direction.normalized();
  if (!(c.amplitude_scale >= 0.0)) throw InputError("tissue.motion.amplitude_scale", "must be non-negative");
  amplitude_ *= c.amplitude_scale;  // before the cap: max_speed bounds the scaled motion
  period_ = c.period;
  phase_ = c.phase;
  n_ = c.lujan_exponent;
  if (!(c.max_speed >= 0.0)) throw InputError("tissue.motion.max_speed", "must be non-negative");
  if (c.max_speed > 0.0) {
    const double peak = peak_speed();  // before the cap
    if (peak > c.max_speed) amplitude_ *= c.max_speed / peak;
  }
}

double BoundaryMotion::peak_speed() const {
  if (kind_ == Kind::kNone) return 0.0;
  if (kind_ == Kind::kSine) return 2.0 * std::numbers::pi / period_ * amplitude_.norm();
  // Lujan's waveform: the velocity's largest norm over one period, sampled, then refined by
  // golden-section search about the best sample (smooth and unimodal there).
  constexpr int kSamples = 400;
  const auto speed = [&](double t) { return velocity(t).norm(); };
  int best = 0;
  for (int i = 1; i < kSamples; ++i)
    if (speed(period_ * i / kSamples) > speed(period_ * best / kSamples)) best = i;
  double a = period_ * (best - 1) / kSamples, b = period_ * (best + 1) / kSamples;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 60; ++k) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (speed(c) > speed(d)) b = d;
    else a = c;
  }
  return std::max(speed(0.5 * (a + b)), speed(period_ * best / kSamples));
}

Vec3 BoundaryMotion::displacement(double t) const {
  using std::numbers::pi;
  switch (kind_) {
    case Kind::kNone: return Vec3::Zero();
    case Kind::kSine: return (std::sin(2.0 * pi * t / period_ + phase_) - std::sin(phase_)) * amplitude_;
    case Kind::kLujan:
      return (std::pow(std::cos(-phase_), 2 * n_) - std::pow(std::cos(pi * t / period_ - phase_), 2 * n_)) * amplitude_;
  }
  return Vec3::Zero();
}

Vec3 BoundaryMotion::velocity(double t) const {
  using std::numbers::pi;
  switch (kind_) {
    case Kind::kNone: return Vec3::Zero();
    case Kind::kSine: return (2.0 * pi / period_) * std::cos(2.0 * pi * t / period_ + phase_) * amplitude_;
    case Kind::kLujan: {
      // d/dt [-c^{2n}] = 2n c^{2n-1} sin(a) (pi / tau), a = pi t / tau - phi, c = cos(a)
      const double a = pi * t / period_ - phase_;
      return (2.0 * n_ * std::pow(std::cos(a), 2 * n_ - 1) * std::sin(a) * (pi / period_)) * amplitude_;
    }
  }
  return Vec3::Zero();
}

}  // namespace needlesteer::scene
