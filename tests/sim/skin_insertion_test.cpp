// The insertion model over two bodies (skin, gap, gel; sim/verification_insertion_bodies.hpp):
// without friction nothing holds the needle in the gap; retraction removes the gel's points and
// frees the tip, and pushing on punctures the gel again.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "sim/simulator.hpp"
#include "sim/verification_insertion_bodies.hpp"

namespace needlesteer::sim {
namespace {

TEST(SkinInsertion, WithoutFrictionTheGapForceIsZero) {
  InsertionConfig ins;
  ins.friction = ShaftFriction::kNone;
  const SkinInsertionStats st = run_skin_insertion(ins);
  EXPECT_EQ(st.punctures, 2);
  EXPECT_GE(st.gap_steps, 10);
  EXPECT_LT(st.gap_force, 1e-9);                            // lateral rows only, normal to the straight shaft
  EXPECT_GT(st.min_tissue_force, 0.9 * ins.cutting_force);  // the tip cuts inside either body
  // Inside, the force is the cutting force alone (measured 1e-15 relative; the Coulomb case is a
  // row of needlesteer verify).
  EXPECT_GE(st.tissue_steps, 300);
  EXPECT_LT(st.tissue_force_err, 1e-12);
  EXPECT_EQ(st.in_gap, 0);
  EXPECT_EQ(st.wrong_body, 0);
}

int points_in(const Simulator& sim, const SimState& s, int body) {
  int n = 0;
  for (const ShaftPoint& p : s.shaft_points) n += sim.model().tissue().body_of_tet(p.at.tet) == body ? 1 : 0;
  return n;
}

TEST(SkinInsertion, RetractionFreesTheTipAndTheGelIsPuncturedAgain) {
  const auto model = skin_gap_gel_model(InsertionConfig{});
  Simulator sim(model);
  const double L = model->needle().length(), step = 1e-4;  // m per step
  double tip_x = -0.014;
  auto base = [&] { return Pose{Vec3(tip_x - L, 0, 0), Mat3::Identity()}; };
  SimState s = sim.initial_state(base());
  int punctures = 0;
  auto move = [&](double dx, int steps) {
    for (int k = 0; k < steps; ++k) {
      tip_x += dx;
      const StepReport r = sim.step(s, base());
      punctures += r.punctured_now ? 1 : 0;
    }
  };
  move(step, 300);  // tip near x = 16 mm: in the gel
  ASSERT_EQ(punctures, 2);
  ASSERT_EQ(s.tip_body, 0);
  ASSERT_GE(points_in(sim, s, 0), 2);
  ASSERT_EQ(points_in(sim, s, 1), 1);
  move(-step, 200);  // back to x = -4 mm: in the gap (the gel's surface tents out with the tip to -1.5 mm)
  EXPECT_EQ(s.tip_body, -1);
  EXPECT_EQ(points_in(sim, s, 0), 0);  // the gel's points are gone with its entry point
  EXPECT_EQ(points_in(sim, s, 1), 1);
  EXPECT_TRUE(s.punctured);
  move(step, 100);  // on again: the gel's surface is found by contact and punctured again
  EXPECT_EQ(punctures, 3);
  EXPECT_EQ(s.tip_body, 0);
  EXPECT_GE(points_in(sim, s, 0), 1);
  move(-step, 400);  // out of both bodies (to x = -34 mm)
  EXPECT_FALSE(s.punctured);
  EXPECT_TRUE(s.shaft_points.empty());
  EXPECT_EQ(s.tip_body, -1);
}

}  // namespace
}  // namespace needlesteer::sim
