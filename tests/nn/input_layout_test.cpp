// The input / output layouts (nn/input_layout.hpp): the paper's is the sample row itself; the
// needle-frame one is invariant under a rigid motion of the whole scene, its Delta X frame is
// the EEF's, and the names identify a layout.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "core/pose.hpp"
#include "core/rng.hpp"
#include "nn/input_layout.hpp"

namespace needlesteer::nn {
namespace {

Vec3 random_unit(Rng& r) { return Vec3(r.normal(), r.normal(), r.normal()).normalized(); }

SampleGeometry random_geometry(std::uint64_t seed) {
  Rng r(seed);
  SampleGeometry g;
  const Pose eef{Vec3(r.uniform(-0.1, 0.0), r.uniform(-0.02, 0.02), r.uniform(-0.02, 0.02)),
                 so3_exp(Vec3(r.uniform(-0.5, 0.5), r.uniform(-0.5, 0.5), r.uniform(-0.5, 0.5)))};
  g.e_p = Vec3(r.normal(0, 1e-3), r.normal(0, 1e-3), r.normal(0, 1e-3));
  g.e_rcm = Vec3(r.normal(0, 1e-4), r.normal(0, 1e-4), r.normal(0, 1e-4));
  g.tip_direction = random_unit(r);
  g.aim_direction = random_unit(r);
  g.entry_point = Vec3(r.normal(0, 1e-3), r.normal(0, 1e-3), r.normal(0, 1e-3));
  g.target_step = Vec3(r.normal(0, 4e-5), r.normal(0, 4e-5), r.normal(0, 4e-5));
  g.paper << eef.to_vector(), g.e_p, r.uniform(0, 0.1), r.uniform(0, 0.1), g.e_rcm;
  return g;
}

// The scene moved rigidly: x -> Q x + c (points), v -> Q v (vectors), the EEF rotation Q R.
SampleGeometry moved(const SampleGeometry& g, const Mat3& Q, const Vec3& c) {
  SampleGeometry m = g;
  const Pose eef = Pose::from_vector(g.paper.head<6>());
  const Pose eef_moved{Q * eef.p + c, Q * eef.R};
  m.e_p = Q * g.e_p;
  m.e_rcm = Q * g.e_rcm;
  m.tip_direction = Q * g.tip_direction;
  m.aim_direction = Q * g.aim_direction;
  m.target_step = Q * g.target_step;
  m.entry_point = Q * g.entry_point + c;
  m.paper << eef_moved.to_vector(), m.e_p, g.paper[9], g.paper[10], m.e_rcm;
  return m;
}

TEST(InputLayout, PaperIsTheSampleRowAndDeltaXAsCommanded) {
  const SampleGeometry g = random_geometry(1);
  EXPECT_EQ(layout_input(InputLayout::kPaper, g), Eigen::VectorXd(g.paper));
  Vec6 d;
  d << 1e-5, -2e-5, 3e-5, 1e-4, 0, -1e-4;
  EXPECT_EQ(output_to_layout(InputLayout::kPaper, g.paper.segment<3>(3), d), d);
  EXPECT_EQ(output_from_layout(InputLayout::kPaper, g.paper.segment<3>(3), d), d);
  EXPECT_EQ(layout_input_size(InputLayout::kPaper), 14);
}

TEST(InputLayout, NeedleFrameAtTheIdentityIsTheWorldVectors) {
  SampleGeometry g = random_geometry(2);
  const Vec3 base(-0.08, 0.01, 0.0);
  g.paper.head<6>() << base, Vec3::Zero();
  const Eigen::VectorXd x = layout_input(InputLayout::kNeedleFrame, g);
  ASSERT_EQ(x.size(), kNeedleFrameInputs);
  EXPECT_EQ(x.head<6>(), g.paper.head<6>());
  EXPECT_LT((x.segment<3>(6) - g.e_p).norm(), 1e-18);
  EXPECT_LT((x.segment<3>(9) - g.tip_direction).norm(), 1e-15);
  EXPECT_LT((x.segment<3>(12) - g.aim_direction).norm(), 1e-15);
  EXPECT_LT((x.segment<3>(15) - g.e_rcm).norm(), 1e-18);
  EXPECT_LT((x.segment<3>(18) - (g.entry_point - base)).norm(), 1e-15);
}

TEST(InputLayout, NeedleFrameRefIsNeedleFrameThenTheTargetStepInTheEefFrame) {
  SampleGeometry g = random_geometry(24);
  const Eigen::VectorXd a = layout_input(InputLayout::kNeedleFrame, g);
  const Eigen::VectorXd b = layout_input(InputLayout::kNeedleFrameRef, g);
  ASSERT_EQ(b.size(), kNeedleFrameRefInputs);
  EXPECT_EQ(b.head<kNeedleFrameInputs>(), a);
  const Mat3 R = so3_exp(g.paper.segment<3>(3));
  EXPECT_LT((R * b.tail<3>() - g.target_step).norm(), 1e-18);
  EXPECT_GT(g.target_step.norm(), 1e-6);  // guard: there is a step to see
  // A stopped target: the same input but for the last three values, which are zero.
  g.target_step.setZero();
  const Eigen::VectorXd c = layout_input(InputLayout::kNeedleFrameRef, g);
  EXPECT_EQ(c.head<kNeedleFrameInputs>(), a);
  EXPECT_EQ(c.tail<3>(), Eigen::Vector3d::Zero());
}

TEST(InputLayout, NeedleFrameIsInvariantUnderARigidMotionOfTheScene) {
  for (std::uint64_t seed = 3; seed < 23; ++seed) {
    const SampleGeometry g = random_geometry(seed);
    Rng r(seed + 100);
    const Mat3 Q = so3_exp(Vec3(r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-2, 2)));
    const Vec3 c(r.normal(0, 0.1), r.normal(0, 0.1), r.normal(0, 0.1));
    const SampleGeometry m = moved(g, Q, c);
    const Eigen::VectorXd a = layout_input(InputLayout::kNeedleFrame, g);
    const Eigen::VectorXd b = layout_input(InputLayout::kNeedleFrame, m);
    EXPECT_GT((a.head<6>() - b.head<6>()).norm(), 1e-3) << seed;  // guard: the pose itself moved
    EXPECT_LT((a.tail<15>() - b.tail<15>()).norm(), 1e-12) << seed;
    const Eigen::VectorXd ar = layout_input(InputLayout::kNeedleFrameRef, g);
    const Eigen::VectorXd br = layout_input(InputLayout::kNeedleFrameRef, m);
    EXPECT_LT((ar.tail<18>() - br.tail<18>()).norm(), 1e-12) << seed;
    // The paper's layout is not invariant (its e_p and e_rcm are world vectors).
    EXPECT_GT((layout_input(InputLayout::kPaper, g).segment<3>(6) - layout_input(InputLayout::kPaper, m).segment<3>(6))
                  .norm(),
              1e-6)
        << seed;
    // A needle-frame Delta X means the same motion relative to the needle in both scenes.
    Vec6 local;
    local << 2e-5, -1e-5, 3e-6, 4e-4, -2e-4, 1e-4;
    const Vec6 wa = output_from_layout(InputLayout::kNeedleFrame, g.paper.segment<3>(3), local);
    const Vec6 wb = output_from_layout(InputLayout::kNeedleFrame, m.paper.segment<3>(3), local);
    EXPECT_LT((Q * wa.head<3>() - wb.head<3>()).norm(), 1e-18) << seed;
    EXPECT_LT((Q * wa.tail<3>() - wb.tail<3>()).norm(), 1e-16) << seed;
    EXPECT_LT((output_to_layout(InputLayout::kNeedleFrame, m.paper.segment<3>(3), wb) - local).norm(), 1e-16) << seed;
  }
}

TEST(InputLayout, NeedleFrameDeltaXIsInTheEefFrame) {
  // The EEF turned 90 deg about z: its x axis is world y. A push along the needle (local a) is
  // world +y; a world +x step is local -b.
  const Vec3 r(0, 0, M_PI / 2);
  Vec6 along;
  along << 1e-4, 0, 0, 0, 0, 0;
  const Vec6 w = output_from_layout(InputLayout::kNeedleFrame, r, along);
  EXPECT_LT((w.head<3>() - Vec3(0, 1e-4, 0)).norm(), 1e-18);
  Vec6 world_x;
  world_x << 1e-4, 0, 0, 0, 0, 1e-3;
  const Vec6 l = output_to_layout(InputLayout::kNeedleFrame, r, world_x);
  EXPECT_LT((l.head<3>() - Vec3(0, -1e-4, 0)).norm(), 1e-18);
  EXPECT_LT((l.tail<3>() - Vec3(0, 0, 1e-3)).norm(), 1e-18);  // about z: the same axis
}

TEST(InputLayout, NamesIdentifyALayout) {
  for (const InputLayout l : kAllLayouts) {
    EXPECT_EQ(static_cast<int>(layout_input_names(l).size()), layout_input_size(l));
    EXPECT_EQ(static_cast<int>(layout_output_names(l).size()), kLayoutOutputs);
    EXPECT_EQ(layout_of(layout_input_names(l), layout_output_names(l)), l);
    EXPECT_EQ(layout_from_name(layout_name(l)), l);
  }
  EXPECT_FALSE(layout_of(layout_input_names(InputLayout::kPaper), layout_output_names(InputLayout::kNeedleFrame)));
  EXPECT_FALSE(layout_of(layout_input_names(InputLayout::kNeedleFrame), layout_output_names(InputLayout::kPaper)));
  EXPECT_FALSE(layout_from_name("world"));
}

}  // namespace
}  // namespace needlesteer::nn
