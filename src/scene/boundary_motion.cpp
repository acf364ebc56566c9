#include "scene/boundary_motion.hpp"
#include "core/layers.hpp"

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
  period_ = c.period;
  phase_ = c.phase;
  n_ = c.lujan_exponent;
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
