// A short insertion in the liver scenario (paper IV.D): the needle, held by the UR3e, punctures
// the abdominal wall, crosses the gap, punctures the breathing liver and reaches a tumour
// 15 mm inside it under iso-constraint control; the trial ends done.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>

#include "control/insertion_trial.hpp"

namespace needlesteer::control {
namespace {

// liver_respiration.yaml, but a near tumour (40 mm from the entry) and a faster virtual target.
TrialConfig short_liver_config() {
  TrialConfig c;
  TissueConfig& t = c.tissue;
  t.mesh.source = "liver_phantom";
  t.mesh.volume = "liver";
  t.material = {8e3, 0.4, 1060.0};
  t.clamp = "diaphragm";
  t.motion.waveform = "lujan";
  t.motion.axis_amplitudes = Vec3(0.0013, -0.0119, 0.0038);
  t.motion.period = 4.0;
  t.skin.volume = "skin";
  t.skin.clamp = "skin_rim";
  t.skin.motion_gain = Vec3(1, 1, 0.5);
  c.start.entry_face = "skin_outer";
  c.start.direction = Vec3(0, 0, -1);
  c.start.orientation = "trajectory";
  c.start.tip_offset = 0.002;
  c.trajectory.target_speed = 5e-3;
  c.targets.sampling = "region";
  c.targets.centre = Vec3(-0.030, 0.0, 0.035);
  c.targets.radius = 0.003;
  c.insertion.constraint_spacing = 0.01;
  c.insertion.friction = ShaftFriction::kCoulomb;
  c.robot.kind = "ur3e";
  c.robot.max_linear_speed = 0.025;
  c.controller.kind = "iso-constraint";
  c.controller.weights.position = 1;
  c.controller.weights.theta1 = 0.02;
  c.controller.weights.theta2 = 0.005;
  c.controller.weights.rcm = 0.1;
  c.controller.weights.rcm_radius = 1e-3;
  c.controller.look_ahead = 0.02;
  c.record.every = 1;
  c.record.shape_every = 0;
  return c;
}

TEST(LiverInsertion, ReachesANearTumourThroughTheWallUnderRespirationAndEndsDone) {
  const TrialConfig c = short_liver_config();
  auto program = make_trial_program(c);
  StopFlag stop{false};
  const TrialResult r = program->run(0, 5, stop);
  ASSERT_EQ(r.status, TrialStatus::kDone) << r.reason;
  const StepSample& last = r.steps.back();
  // The path is 40 +- 3 mm long; the trial ends when the tip is that deep along it.
  EXPECT_GT(last.depth, 0.035);
  // The tumour moved with the liver, up to 12.5 mm over the breath; the tip must end on the
  // tumour (a tumour is a few mm across; the paper's RFCN ends within 1 mm): measured 0.82 mm.
  EXPECT_LT(last.tip_error, 2e-3);
  int in_liver = 0;
  for (const StepSample& s : r.steps) in_liver += s.n_constraints > 1;
  EXPECT_GT(in_liver, 0);
}

}  // namespace
}  // namespace needlesteer::control
