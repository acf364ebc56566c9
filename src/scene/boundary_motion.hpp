#pragma once
#include "core/layers.hpp"
// Prescribed motion of the clamped face (the moving gel; respiration on the liver's diaphragm
// surface): a translation d(t) = w(t) a applied to every clamped node, a = amplitude * direction
// or, when non-zero, axis_amplitudes (per axis, in phase).
//   none:  w = 0
//   sine:  w = sin(2 pi t / period + phi) - sin(phi)                (amplitude = peak)
//   lujan: w = cos^{2n}(-phi) - cos^{2n}(pi t / period - phi)       (amplitude = peak-to-peak b)
// Lujan's model is z(t) = z0 - b cos^{2n}(pi t / tau - phi) (docs/references.md#respiration); d(t) = z(t) - z(0),
// so d(0) = 0: the tissue starts at rest in its mesh configuration and there is no jump at t = 0.
#include "core/pose.hpp"
#include "scene/scene_config.hpp"

namespace needlesteer::scene {

class BoundaryMotion {
 public:
  BoundaryMotion() = default;
  /// Throws InputError for a zero direction or an unknown waveform.
  explicit BoundaryMotion(const MotionConfig& config);

  /// Displacement of the clamped nodes at time t (m).
  Vec3 displacement(double t) const;
  /// Its time derivative (m/s).
  Vec3 velocity(double t) const;
  /// The largest |velocity| over one period (m/s), after tissue.motion.max_speed's cap.
  double peak_speed() const;
  bool moving() const { return kind_ != Kind::kNone && amplitude_.norm() > 0.0; }

 private:
  enum class Kind { kNone, kSine, kLujan };
  Kind kind_ = Kind::kNone;
  double period_ = 1.0, phase_ = 0.0;
  Vec3 amplitude_ = Vec3::Zero();  // a (m)
  int n_ = 1;
};

}  // namespace needlesteer::scene
