#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>

#include "core/error.hpp"
#include "scene/boundary_motion.hpp"

namespace needlesteer::scene {
namespace {

MotionConfig motion(const std::string& waveform) {
  MotionConfig m;
  m.waveform = waveform;
  m.amplitude = 0.01;
  m.period = 4.0;
  m.direction = {0, 0, 2};
  return m;
}

TEST(BoundaryMotion, NoneNeverMoves) {
  const BoundaryMotion b(MotionConfig{});
  EXPECT_FALSE(b.moving());
  EXPECT_EQ(b.displacement(1.3), Vec3::Zero());
}

TEST(BoundaryMotion, SineStartsAtZeroAndPeaksAtAQuarterPeriod) {
  const BoundaryMotion b(motion("sine"));
  EXPECT_TRUE(b.moving());
  EXPECT_NEAR(b.displacement(0.0).norm(), 0.0, 1e-15);
  EXPECT_NEAR((b.displacement(1.0) - Vec3(0, 0, 0.01)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((b.displacement(3.0) - Vec3(0, 0, -0.01)).norm(), 0.0, 1e-15);
}

TEST(BoundaryMotion, LujanStartsAtRestAndReachesThePeakToPeakAmplitude) {
  for (int n : {1, 2, 3}) {
    MotionConfig c = motion("lujan");
    c.lujan_exponent = n;
    const BoundaryMotion b(c);
    EXPECT_NEAR(b.displacement(0.0).norm(), 0.0, 1e-15);
    EXPECT_NEAR(b.displacement(2.0).z(), 0.01, 1e-15);  // half period: cos = 0
    EXPECT_NEAR(b.displacement(4.0).norm(), 0.0, 1e-15);
  }
}

TEST(BoundaryMotion, VelocityIsTheDerivativeOfTheDisplacement) {
  for (const char* w : {"sine", "lujan"}) {
    const BoundaryMotion b(motion(w));
    for (double t : {0.3, 1.1, 2.7}) {
      const double h = 1e-6;
      const Vec3 fd = (b.displacement(t + h) - b.displacement(t - h)) / (2 * h);
      ASSERT_GT(fd.norm(), 1e-4) << w << " " << t;
      EXPECT_NEAR((b.velocity(t) - fd).norm(), 0.0, 1e-8) << w << " " << t;
    }
  }
}

// Respiration (liver studies): per-axis peak-to-peak amplitudes b_k and Lujan's phase phi.
// Lujan's z_k(t) = z0 - b_k cos^{2n}(pi t / tau - phi) (docs/references.md#respiration), written out here from the
// formula; the displacement is z(t) - z(0).
TEST(BoundaryMotion, LujanWithAxisAmplitudesAndPhaseFollowsTheFormula) {
  MotionConfig c;
  c.waveform = "lujan";
  c.axis_amplitudes = Vec3(0.0013, -0.0119, 0.0038);
  c.period = 4.2;
  c.phase = 0.7;
  c.lujan_exponent = 3;
  c.direction = Vec3::Zero();  // unused with axis amplitudes
  const BoundaryMotion b(c);
  ASSERT_TRUE(b.moving());
  const auto z = [&](double t) -> Vec3 {
    const double k = std::cos(3.141592653589793 * t / 4.2 - 0.7);
    return Vec3(-0.0013, 0.0119, -0.0038) * (k * k * k * k * k * k);  // - b cos^6, z0 = 0
  };
  for (double t : {0.0, 0.4, 1.3, 2.1, 3.77, 8.0}) {
    EXPECT_NEAR((b.displacement(t) - (z(t) - z(0.0))).norm(), 0.0, 1e-15) << t;
    const double h = 1e-6;
    EXPECT_NEAR((b.velocity(t) - (z(t + h) - z(t - h)) / (2 * h)).norm(), 0.0, 1e-9) << t;
  }
  // Peak to peak: the largest minus the smallest displacement over a period is b, per axis.
  Vec3 lo = Vec3::Constant(1.0), hi = Vec3::Constant(-1.0);
  for (int i = 0; i <= 4200; ++i) {
    const Vec3 d = b.displacement(i * 1e-3);
    lo = lo.cwiseMin(d), hi = hi.cwiseMax(d);
  }
  EXPECT_NEAR(((hi - lo) - c.axis_amplitudes.cwiseAbs()).norm(), 0.0, 1e-8);  // sampled every 1 ms
}

// max_speed caps the amplitude so the peak speed is the cap (sine: 2 pi a / T), and leaves a
// slower motion alone.
TEST(BoundaryMotion, MaxSpeedScalesAFasterMotionDownToIt) {
  MotionConfig c = motion("sine");
  c.amplitude = 4e-3;
  c.period = 3.0;
  c.phase = 0.4;
  const double free_peak = 2 * 3.141592653589793 * 4e-3 / 3.0;  // 8.4 mm/s
  EXPECT_NEAR(BoundaryMotion(c).peak_speed(), free_peak, 1e-6 * free_peak);
  c.max_speed = 4e-3;
  const BoundaryMotion capped(c);
  EXPECT_NEAR(capped.peak_speed(), 4e-3, 1e-8);
  // The amplitude is scaled by 4 / 8.4: d(t) = (sin(2 pi t / T + phi) - sin(phi)) a, so d(t) +
  // sin(phi) a peaks at |a|.
  const double a = 4e-3 * 4e-3 / free_peak;
  const Vec3 offset = std::sin(0.4) * a * c.direction.normalized();
  double largest = 0.0;
  for (int i = 0; i < 30000; ++i) largest = std::max(largest, (capped.displacement(i * 1e-4) + offset).norm());
  EXPECT_NEAR(largest, a, 1e-9);
  c.max_speed = 9e-3;  // above the motion's peak: unchanged
  EXPECT_EQ(BoundaryMotion(c).displacement(0.7), BoundaryMotion([&] {
                                                   MotionConfig u = c;
                                                   u.max_speed = 0.0;
                                                   return u;
                                                 }())
                                                     .displacement(0.7));
}

// amplitude_scale multiplies the per-axis breathing (its shape kept) before max_speed caps it.
TEST(BoundaryMotion, AmplitudeScaleMultipliesTheMotionBeforeTheCap) {
  MotionConfig c = motion("lujan");
  c.axis_amplitudes = Vec3(1.3e-3, -11.9e-3, 3.8e-3);
  const BoundaryMotion unit(c);
  c.amplitude_scale = 1.7;
  const BoundaryMotion scaled(c);
  for (const double t : {0.3, 1.1, 2.9})
    EXPECT_NEAR((scaled.displacement(t) - 1.7 * unit.displacement(t)).norm(), 0.0, 1e-15) << t;
  EXPECT_NEAR(scaled.peak_speed(), 1.7 * unit.peak_speed(), 1e-9 * unit.peak_speed());
  c.max_speed = 1.2 * unit.peak_speed();  // the scaled motion is faster than this: capped to it
  EXPECT_NEAR(BoundaryMotion(c).peak_speed(), c.max_speed, 1e-9 * c.max_speed);
  c.amplitude_scale = -0.5;
  EXPECT_THROW(BoundaryMotion{c}, InputError);
}

TEST(BoundaryMotion, LujansPeakSpeedIsTheVelocitysLargestNorm) {
  for (const int n : {1, 2, 3}) {
    MotionConfig c = motion("lujan");
    c.lujan_exponent = n;
    c.phase = 0.3;
    const BoundaryMotion b(c);
    double dense = 0.0;
    for (int i = 0; i < 400000; ++i) dense = std::max(dense, b.velocity(c.period * i / 400000.0).norm());
    EXPECT_NEAR(b.peak_speed(), dense, 1e-9 * dense) << n;
    EXPECT_GE(b.peak_speed(), dense) << n;  // the search finds the peak, the samples come near it
  }
}

TEST(BoundaryMotion, RejectsAZeroDirection) {
  MotionConfig c = motion("sine");
  c.direction = Vec3::Zero();
  EXPECT_THROW(BoundaryMotion{c}, InputError);
}

}  // namespace
}  // namespace needlesteer::scene
