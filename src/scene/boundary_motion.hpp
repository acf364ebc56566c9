#pragma once
// Prescribed motion of the clamped face (the moving gel; respiration uses the same waveform):
// a rigid translation d(t) = amplitude * w(t) * direction applied to every clamped node.
//   none:  w = 0
//   sine:  w = sin(2 pi t / period)                     (amplitude = peak)
//   lujan: w = 1 - cos^{2n}(pi t / period)              (amplitude = peak-to-peak b)
// Lujan's model is z(t) = z0 - b cos^{2n}(pi t / tau - phi) (REFERENCES.md); we take phi = 0 and
// shift it so that d(0) = 0: the tissue starts at rest in its mesh configuration and there is
// no jump at t = 0.
#include "core/pose.hpp"
#include "scene/scene_config.hpp"

namespace needlesteer {

class BoundaryMotion {
 public:
  BoundaryMotion() = default;
  /// Throws InputError for a zero direction or an unknown waveform.
  explicit BoundaryMotion(const MotionConfig& config);

  /// Displacement of the clamped nodes at time t (m).
  Vec3 displacement(double t) const;
  /// Its time derivative (m/s).
  Vec3 velocity(double t) const;
  bool moving() const { return kind_ != Kind::kNone && amplitude_ > 0.0; }

 private:
  enum class Kind { kNone, kSine, kLujan };
  Kind kind_ = Kind::kNone;
  double amplitude_ = 0.0, period_ = 1.0;
  Vec3 direction_ = Vec3::UnitZ();
  int n_ = 1;
};

}  // namespace needlesteer
