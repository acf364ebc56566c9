#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "control/controller.hpp"
#include "control/open_loop_controller.hpp"
#include "core/error.hpp"

namespace needlesteer::control {
namespace {

TEST(LimitIncrement, ClampsTranslationAndRotationSeparatelyKeepingDirections) {
  RobotConfig robot;  // 5 mm/s, 0.2 rad/s
  const double dt = 0.02;
  Vec6 d;
  d << 0.001, 0.001, 0, 0, 0, 0.1;
  const Vec6 l = limit_increment(d, robot, dt);
  EXPECT_NEAR(l.head<3>().norm(), 5e-3 * dt, 1e-15);
  EXPECT_NEAR(l.head<3>().normalized().dot(d.head<3>().normalized()), 1.0, 1e-15);
  EXPECT_NEAR(l.tail<3>().norm(), 0.2 * dt, 1e-15);
  Vec6 small;
  small << 1e-5, 0, 0, 0, 1e-4, 0;
  EXPECT_EQ(limit_increment(small, robot, dt), small);
}

TEST(OpenLoopController, PushesAlongTheInitialAxisAtTheInsertionSpeed) {
  ControllerSetup setup;
  setup.insertion_axis = Vec3(0, 3, 4);
  setup.insertion_speed = 2e-3;
  setup.dt = 0.02;
  auto c = make_controller(ControllerConfig{}, setup);
  EXPECT_EQ(c->name(), "open-loop");
  ControlContext ctx;
  ctx.objectives.e_p = Vec3(1, 1, 1);  // ignored: open loop
  const Vec6 d = c->command(ctx);
  Vec6 expected;
  expected << 0, 0.6 * 4e-5, 0.8 * 4e-5, 0, 0, 0;
  EXPECT_NEAR((d - expected).norm(), 0.0, 1e-18);
  EXPECT_EQ(c->command(ctx), d);  // the same every step
}

TEST(OpenLoopController, UnknownKindIsAnInputError) {
  ControllerConfig cfg;
  cfg.kind = "telepathy";
  EXPECT_THROW(make_controller(cfg, ControllerSetup{}), InputError);
}

}  // namespace
}  // namespace needlesteer::control
