#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "scene/target_sampler.hpp"
#include "scene/tissue_scene.hpp"

namespace needlesteer::scene {
namespace {

struct Fixture {
  TissueConfig tissue;
  NeedleStartConfig start;
  Fixture() {
    tissue.mesh.cells_x = 6;
    tissue.mesh.cells_y = 4;
    tissue.mesh.cells_z = 4;
  }
};

double angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

TEST(TargetSampler, StraightTargetsAreTenCentimetresAwayInsideTheConeAndTheGel) {
  Fixture f;
  const TissueScene scene(f.tissue, f.start);
  TrajectoryConfig traj;
  TargetConfig targets;
  double widest = 0.0;
  for (int i = 0; i < 40; ++i) {
    Rng rng = trajectory_rng(1234 + static_cast<unsigned>(i), i);
    const PathShape p = sample_trajectory(traj, targets, scene.rest_locator(), scene.clearance(), scene.entry_point(),
                                          scene.entry_direction(), rng);
    const Vec3 end = p.end();
    EXPECT_NEAR((end - scene.entry_point()).norm(), 0.10, 1e-12);
    const double a = angle(end - scene.entry_point(), scene.entry_direction());
    EXPECT_LE(a, targets.max_angle + 1e-12);
    widest = std::max(widest, a);
    EXPECT_TRUE(scene.rest_locator().locate(end).has_value());
    EXPECT_GE(scene.clearance()(end), targets.boundary_margin);
    EXPECT_GT(end.x(), 0.06);  // the far part of a 12 cm gel
  }
  EXPECT_GT(widest, 0.05);  // targets do spread around the axis
}

TEST(TargetSampler, ArcsHaveTheTrajectoryLengthAndSampledCurvature) {
  Fixture f;
  const TissueScene scene(f.tissue, f.start);
  TrajectoryConfig traj;
  traj.shape = "arc";
  TargetConfig targets;
  for (int i = 0; i < 20; ++i) {
    Rng rng = trajectory_rng(99, i);
    const PathShape p = sample_trajectory(traj, targets, scene.rest_locator(), scene.clearance(), scene.entry_point(),
                                          scene.entry_direction(), rng);
    EXPECT_DOUBLE_EQ(p.length(), 0.10);
    EXPECT_GE(p.curvature(), traj.min_curvature);
    EXPECT_LE(p.curvature(), traj.max_curvature);
    EXPECT_NEAR((p.tangent(0.0) - scene.entry_direction()).norm(), 0.0, 1e-12);
    EXPECT_LE(angle(p.end() - p.entry(), scene.entry_direction()), targets.max_angle + 1e-12);
    EXPECT_GE(scene.clearance()(p.end()), targets.boundary_margin);
  }
}

TEST(TargetSampler, IsDeterministicPerSeedAndDiffersBetweenSeeds) {
  Fixture f;
  const TissueScene scene(f.tissue, f.start);
  TrajectoryConfig traj;
  TargetConfig targets;
  auto draw = [&](std::uint64_t seed, int index) {
    Rng rng = trajectory_rng(seed, index);
    return sample_trajectory(traj, targets, scene.rest_locator(), scene.clearance(), scene.entry_point(),
                             scene.entry_direction(), rng)
        .end();
  };
  EXPECT_EQ(draw(7, 3), draw(7, 3));
  EXPECT_GT((draw(7, 3) - draw(8, 3)).norm(), 1e-6);
  EXPECT_GT((draw(7, 3) - draw(7, 4)).norm(), 1e-6);
}

TEST(TargetSampler, ImpossibleSettingsAreAnInputError) {
  Fixture f;
  const TissueScene scene(f.tissue, f.start);
  TrajectoryConfig traj;
  traj.length = 0.5;  // longer than the gel
  TargetConfig targets;
  targets.max_attempts = 50;
  Rng rng = trajectory_rng(1, 0);
  EXPECT_THROW(sample_trajectory(traj, targets, scene.rest_locator(), scene.clearance(), scene.entry_point(),
                                 scene.entry_direction(), rng),
               InputError);
}

TEST(TissueScene, EntryAtTheCentreOfTheEntryFaceAndTheClampOnItsFace) {
  Fixture f;
  const TissueScene scene(f.tissue, f.start);
  EXPECT_NEAR(scene.entry_point().norm(), 0.0, 1e-12);  // default box: face x- centred on the axis
  const auto clamped = scene.mesh().nodes_with_tag("y-");
  EXPECT_EQ(scene.tissue().fixed_nodes(), clamped);
  EXPECT_EQ(static_cast<int>(clamped.size()), (6 + 1) * (4 + 1));
  EXPECT_THROW(TissueScene(f.tissue,
                           [] {
                             NeedleStartConfig s;
                             s.entry_face = "nope";
                             return s;
                           }()),
               InputError);
  TissueConfig bad = f.tissue;
  bad.clamp = "w+";
  EXPECT_THROW(TissueScene(bad, f.start), InputError);
}

TEST(TissueScene, NeedleStartPoseNormalAndAlongTheTrajectory) {
  Fixture f;
  f.start.tip_offset = 0.002;
  const TissueScene scene(f.tissue, f.start);
  const Vec3 d = Vec3(1, 0.2, 0).normalized();
  const PathShape path = PathShape::straight(scene.entry_point(), d, 0.1);
  const Pose normal = scene.needle_start_pose(f.start, 0.15, path);
  EXPECT_NEAR((normal.R * Vec3::UnitX() - Vec3::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((normal.p - Vec3(-0.152, 0, 0)).norm(), 0.0, 1e-12);
  NeedleStartConfig along = f.start;
  along.orientation = "trajectory";
  const Pose aligned = scene.needle_start_pose(along, 0.15, path);
  EXPECT_NEAR((aligned.R * Vec3::UnitX() - d).norm(), 0.0, 1e-12);
  EXPECT_NEAR((aligned.p + 0.152 * d - scene.entry_point()).norm(), 0.0, 1e-12);
}

TEST(TissueScene, ClampPoseFollowsTheMotion) {
  Fixture f;
  f.tissue.motion.waveform = "sine";
  f.tissue.motion.amplitude = 0.005;
  f.tissue.motion.period = 2.0;
  const TissueScene scene(f.tissue, f.start);
  EXPECT_NEAR((scene.clamp_pose(0.5).p - Vec3(0, 0, 0.005)).norm(), 0.0, 1e-15);
}

TEST(TargetSampler, GridCellsAreABijectionAndEveryPrefixSpreads) {
  for (int n : {1, 4, 20, 500}) {
    std::vector<int> seen(static_cast<size_t>(n), 0);
    for (int i = 0; i < n; ++i) ++seen[static_cast<size_t>(grid_cell(i, n))];
    for (int k : seen) EXPECT_EQ(k, 1) << n;
  }
  // The first 100 of a 25 x 20 grid reach every fifth of the grid's rows and columns.
  std::vector<int> rows(5, 0), cols(5, 0);
  for (int i = 0; i < 100; ++i) {
    const int c = grid_cell(i, 500);
    ++cols[static_cast<size_t>((c % 25) / 5)];
    ++rows[static_cast<size_t>((c / 25) / 4)];
  }
  for (int k = 0; k < 5; ++k) {
    EXPECT_GE(cols[static_cast<size_t>(k)], 12) << k;
    EXPECT_GE(rows[static_cast<size_t>(k)], 12) << k;
  }
}

TEST(TargetSampler, GridTargetsAreTheCellCentresOfTheAngleSquare) {
  Fixture f;
  const TissueScene scene(f.tissue, f.start);
  TrajectoryConfig traj;
  TargetConfig targets;
  targets.sampling = "grid";
  targets.grid_u = 5;
  targets.grid_v = 4;
  targets.max_angle = 0.3;
  const Vec3 d = scene.entry_direction().normalized(), u = d.unitOrthogonal(), w = d.cross(u);
  std::vector<Vec3> ends;
  for (int i = 0; i < 20; ++i) {
    const PathShape p = grid_trajectory(traj, targets, scene, i);
    const Vec3 r = p.end() - scene.entry_point();
    EXPECT_NEAR(r.norm(), traj.length, 1e-12);
    // Back to the grid angles: tan(a_u) = r.u / r.d, cell centres of [-0.3, 0.3] in 5 and 4 cells.
    const double au = std::atan(r.dot(u) / r.dot(d)), av = std::atan(r.dot(w) / r.dot(d));
    const int c = grid_cell(i, 20);
    EXPECT_NEAR(au, -0.3 + 0.6 * ((c % 5) + 0.5) / 5, 1e-12) << i;
    EXPECT_NEAR(av, -0.3 + 0.6 * ((c / 5) + 0.5) / 4, 1e-12) << i;
    for (const Vec3& e : ends) EXPECT_GT((e - p.end()).norm(), 1e-3);
    ends.push_back(p.end());
  }
  // Symmetric about the entry axis: the cells 0 and 19 are mirror images.
  int first = -1, last = -1;
  for (int i = 0; i < 20; ++i) {
    if (grid_cell(i, 20) == 0) first = i;
    if (grid_cell(i, 20) == 19) last = i;
  }
  ASSERT_GE(first, 0);
  ASSERT_GE(last, 0);
  EXPECT_NEAR((ends[first] - scene.entry_point()).dot(u), -(ends[last] - scene.entry_point()).dot(u), 1e-12);
  EXPECT_NEAR((ends[first] - scene.entry_point()).dot(w), -(ends[last] - scene.entry_point()).dot(w), 1e-12);
  EXPECT_THROW(grid_trajectory(traj, targets, scene, 20), InputError);
  traj.shape = "arc";
  EXPECT_THROW(grid_trajectory(traj, targets, scene, 0), InputError);
  traj.shape = "straight";
  targets.max_angle = 1.1;  // the corners leave the gel
  EXPECT_THROW(grid_trajectory(traj, targets, scene, 0), InputError);
}

}  // namespace
}  // namespace needlesteer::scene
