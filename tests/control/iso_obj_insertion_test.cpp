// End to end: short insertions of both inverse-FE controllers through the trial program.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "control/insertion_trial.hpp"
#include "control_test_util.hpp"

namespace needlesteer::control {
namespace {

// A coarse default gel, a 4 cm straight trajectory up to 10 deg off the needle's initial axis
// (trial 3: 5 deg, its end 3.5 mm off the axis; the needle starts normal to the face: the
// controller must steer). 8 x 6 x 6 cells: shaft points 15.5 mm apart (one element size), 3 on
// the path; on 6 x 4 x 4 cells they are 22 mm apart, 2 on the path, and iso ends 0.16 mm off.
TrialConfig steering_config(const char* kind) {
  TrialConfig c = testing::coarse_gel_trial(0.04, 0.17, kind);
  c.tissue.mesh.cells_x = 8;
  c.tissue.mesh.cells_y = 6;
  c.tissue.mesh.cells_z = 6;
  c.start.tip_offset = 1e-3;
  c.record.shape_every = 0;
  return c;
}

TrialResult run_trial(const TrialConfig& c) { return testing::run_trial_program(c, 3, 11); }

// The requirement: the end error the paper reports for each controller on the straight gel
// (docs/references.md#the-paper: iso-constraint 0.12 mm, obj-constraint 0.24 mm). Measured: iso
// 0.087 mm, obj 0.086 mm, open loop 3.7 mm. On 6 x 4 x 4 cells with points every 10 mm (before
// the points kept one element apart: iso 0.055, obj 0.062 mm) any of these failed both: the commanded step x 0.5
// (controller.*.solve.gain: 0.50 and 1.19 mm), no theta_1 weight (2.1 and 0.85 mm), no
// look-ahead (0.78 and 0.91 mm), the RCM weight x 10 (0.27 and 0.29 mm); gain 0.9, the RCM
// weight x 2 or the damping x 10 pass. (Over 2 cm the tip cannot turn enough: 0.68, 1.05 mm.)
void expect_reaches_target(const char* kind, double max_end_error) {
  const TrialConfig c = steering_config(kind);
  const TrialResult r = run_trial(c);
  ASSERT_EQ(r.status, TrialStatus::kDone) << kind << ": " << r.reason;
  const TrialSummary s = summarize(r);
  // Guard: the straight open-loop push would miss (the target is off the initial axis).
  const Vec3 axis = Vec3::UnitX();
  ASSERT_GT((r.target - r.target.dot(axis) * axis).norm(), 5e-4);
  EXPECT_LT(s.end_tip_error, max_end_error) << kind;
  const TrialResult open = run_trial(steering_config("open-loop"));
  ASSERT_EQ(open.status, TrialStatus::kDone) << open.reason;
  EXPECT_LT(s.end_tip_error, summarize(open).end_tip_error) << kind << " steers better than open loop";
  EXPECT_GT(r.steps.back().inv_ms, 0.0);
  EXPECT_GT(r.steps.back().n_constraints, 3);
  // Every command respected the speed limits.
  for (const StepSample& st : r.steps) {
    EXPECT_LE(st.delta_x.head<3>().norm(), c.robot.max_linear_speed * c.simulation.dt * (1 + 1e-12));
    EXPECT_LE(st.delta_x.tail<3>().norm(), c.robot.max_angular_speed * c.simulation.dt * (1 + 1e-12));
  }
}

TEST(InverseInsertion, IsoConstraintReachesTheTarget) { expect_reaches_target("iso-constraint", 0.12e-3); }
TEST(InverseInsertion, ObjConstraintReachesTheTarget) { expect_reaches_target("obj-constraint", 0.24e-3); }

}  // namespace
}  // namespace needlesteer::control
