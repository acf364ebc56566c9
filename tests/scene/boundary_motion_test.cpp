#include <gtest/gtest.h>

#include "core/error.hpp"
#include "scene/boundary_motion.hpp"

namespace needlesteer {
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

TEST(BoundaryMotion, RejectsAZeroDirection) {
  MotionConfig c = motion("sine");
  c.direction = Vec3::Zero();
  EXPECT_THROW(BoundaryMotion{c}, InputError);
}

}  // namespace
}  // namespace needlesteer
