// The liver scenario's scene (paper IV.D): the phantom's two bodies and their Dirichlet groups,
// respiration on the diaphragm surface, the skin moving by its gain, the tumour (the trajectory's
// end, a material point of the liver) moving with the liver, a user's own .msh with the same
// group names, and bad groups as input errors that list what the mesh has.
#include <gmsh.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include "core/layers.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <tuple>

#include "core/error.hpp"
#include "fem/tissue_static.hpp"
#include "mesh/gmsh_import.hpp"
#include "scene/embedded_trajectory.hpp"
#include "scene/target_sampler.hpp"
#include "scene/tissue_scene.hpp"

namespace needlesteer::scene {
namespace {

// liver_respiration.yaml's tissue and start.
TissueConfig liver_tissue() {
  TissueConfig t;
  t.mesh.source = "liver_phantom";
  t.mesh.volume = "liver";
  t.material = {8e3, 0.4};
  t.clamp = "diaphragm";
  t.motion.waveform = "lujan";
  t.motion.axis_amplitudes = Vec3(0.0013, -0.0119, 0.0038);
  t.motion.period = 4.0;
  t.motion.lujan_exponent = 2;
  t.skin.volume = "skin";
  t.skin.clamp = "skin_rim";
  t.skin.motion_gain = Vec3(0, 0, 0.5);
  return t;
}

NeedleStartConfig liver_start() {
  NeedleStartConfig s;
  s.entry_face = "skin_outer";
  s.direction = Vec3(0, 0, -1);
  s.orientation = "trajectory";
  return s;
}

TEST(LiverScene, TwoBodiesTheEntryOnTheWallAndRespirationOnTheDiaphragm) {
  const TissueScene scene(liver_tissue(), liver_start());
  const TissueModel& m = scene.tissue();
  ASSERT_EQ(m.num_bodies(), 2);
  EXPECT_EQ(m.material(0).young_modulus, 8e3);
  EXPECT_EQ(m.material(1).young_modulus, 20e3);
  EXPECT_NEAR((scene.entry_point() - Vec3(-0.030, 0.0, 0.075)).norm(), 0.0, 1e-9);
  ASSERT_NE(scene.target_body_locator(), nullptr);
  // The tip may puncture the wall's outer face and the liver anywhere on its surface.
  const auto& faces = scene.puncture_faces();
  EXPECT_EQ(faces.front(), "skin_outer");
  EXPECT_NE(std::find(faces.begin(), faces.end(), "liver_surface"), faces.end());
  EXPECT_NE(std::find(faces.begin(), faces.end(), "diaphragm"), faces.end());

  // Dirichlet nodes: the liver's diaphragm nodes move by d(t), the wall's rim by (0, 0, 0.5) d(t).
  const double t = 1.3, tau = 4.0;
  const double w = 1.0 - std::pow(std::cos(std::numbers::pi * t / tau), 4);
  const Vec3 d = w * Vec3(0.0013, -0.0119, 0.0038);
  const Eigen::VectorXd x = scene.fixed_targets(t);
  const std::vector<int>& fixed = m.fixed_nodes();
  ASSERT_EQ(x.size(), 3 * static_cast<Eigen::Index>(fixed.size()));
  const std::vector<int> dia = m.mesh().nodes_with_tag("diaphragm");
  const std::vector<int> rim = m.mesh().nodes_with_tag("skin_rim");
  EXPECT_EQ(fixed.size(), dia.size() + rim.size());
  int liver_fixed = 0;
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const Vec3 moved = x.segment<3>(3 * k) - m.rest_positions().segment<3>(3 * fixed[k]);
    if (m.body_of_node(fixed[k]) == 0) {
      ++liver_fixed;
      EXPECT_NEAR((moved - d).norm(), 0.0, 1e-15);
    } else {
      EXPECT_NEAR((moved - Vec3(0, 0, 0.5 * d.z())).norm(), 0.0, 1e-15);
    }
  }
  EXPECT_EQ(liver_fixed, static_cast<int>(dia.size()));
  EXPECT_NEAR((scene.entry_displacement(t) - Vec3(0, 0, 0.5 * d.z())).norm(), 0.0, 1e-15);
}

// The liver hangs from its diaphragm surface alone (no gravity here): its static equilibrium
// under the moved diaphragm is that rigid translation, exactly, so the tumour at the end of an
// embedded trajectory (a material point of the liver) moves by d(t); the path's part in the wall
// moves with the wall.
TEST(LiverScene, TheTumourMovesWithTheLiverTheEntryWithTheWall) {
  const TissueScene scene(liver_tissue(), liver_start());
  TargetConfig targets;
  targets.sampling = "region";
  targets.centre = Vec3(-0.030, -0.005, 0.0);
  targets.radius = 0.015;
  targets.max_angle = 0.35;
  Rng rng = trajectory_rng(7, 0);
  const PathShape path = region_trajectory(targets, scene, rng);
  EXPECT_LE((path.end() - targets.centre).norm(), targets.radius + 1e-12);
  const EmbeddedTrajectory trajectory(path, scene.mesh(), scene.rest_locator());
  const TissueModel& m = scene.tissue();
  TissueState state = TissueState::at_rest(m);
  // Up to peak inhale (t = 2 s, w = 1) in 10 load steps: one 12 mm jump of the diaphragm nodes
  // would invert the first layer of 24 mm elements in the first Newton iterate.
  for (int k = 1; k <= 10; ++k) {
    state.set_fixed_targets(scene.fixed_targets(0.2 * k));
    const TissueStaticResult r = solve_static(m, state, Eigen::VectorXd::Zero(m.num_dofs()));
    ASSERT_TRUE(r.converged) << k;
  }
  const Vec3 d(0.0013, -0.0119, 0.0038);
  const Vec3 tumour_moved =
      trajectory.point(path.length(), state.x) - trajectory.point(path.length(), m.rest_positions());
  EXPECT_NEAR((tumour_moved - d).norm(), 0.0, 1e-9);
  const Vec3 entry_moved = trajectory.point(0.0, state.x) - trajectory.point(0.0, m.rest_positions());
  EXPECT_NEAR((entry_moved - Vec3(0, 0, 0.5 * d.z())).norm(), 0.0, 1e-9);
}

TEST(LiverScene, RegionTargetsLieInTheBallInsideTheLiverAndTheGridHasDistinctPoints) {
  const TissueScene scene(liver_tissue(), liver_start());
  TargetConfig targets;
  targets.sampling = "region_grid";
  targets.grid_u = 10;
  targets.centre = Vec3(-0.030, -0.005, 0.0);
  targets.radius = 0.020;
  targets.max_angle = 0.35;
  const std::vector<Vec3> lattice = region_lattice(targets);
  EXPECT_EQ(lattice.size(), 552u);  // cell centres of 10^3 in the unit ball: 552
  std::vector<Vec3> ends;
  for (int i = 0; i < 500; i += 7) {
    const PathShape p = region_grid_trajectory(targets, scene, i);
    EXPECT_LE((p.end() - targets.centre).norm(), targets.radius + 1e-12);
    EXPECT_TRUE(scene.target_body_locator()->locate(p.end()).has_value());
    EXPECT_NEAR((p.entry() - scene.entry_point()).norm(), 0.0, 1e-15);
    for (const Vec3& e : ends) EXPECT_GT((e - p.end()).norm(), 1e-3);
    ends.push_back(p.end());
  }
  EXPECT_THROW((void)region_grid_trajectory(targets, scene, 552), InputError);
  targets.centre = Vec3(0.3, 0.0, 0.0);  // outside the body
  Rng rng = trajectory_rng(1, 0);
  EXPECT_THROW((void)region_trajectory(targets, scene, rng), InputError);
}

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("needlesteer_liver_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// A user's own anatomy: a 40 mm block "liver" and a 10 mm slab "skin" 10 mm above it (z), both
// meshed by Gmsh with the documented group names, written in mm.
std::string write_user_msh() {
  const auto path = temp_dir() / "abdomen.msh";
  GmshSession session;
  gmsh::model::add("abdomen");
  namespace occ = gmsh::model::occ;
  const int liver = occ::addBox(-20, -20, -40, 40, 40, 40);
  const int skin = occ::addBox(-30, -30, 10, 60, 60, 10);
  occ::synchronize();
  const auto faces_of = [](int vol) {
    gmsh::vectorpair f;
    gmsh::model::getBoundary({{3, vol}}, f, false, false, false);
    return f;
  };
  std::vector<int> dia, rest, outer, inner, rim;
  for (const auto& [dim, tag] : faces_of(liver)) {
    double x, y, z;
    occ::getCenterOfMass(dim, tag, x, y, z);
    (y > 19.9 ? dia : rest).push_back(tag);
  }
  for (const auto& [dim, tag] : faces_of(skin)) {
    double x, y, z;
    occ::getCenterOfMass(dim, tag, x, y, z);
    (z > 19.9 ? outer : z < 10.1 ? inner : rim).push_back(tag);
  }
  const std::vector<std::tuple<int, std::vector<int>, const char*>> groups = {
      {3, {liver}, "liver"},    {3, {skin}, "skin"},      {2, dia, "diaphragm"}, {2, rest, "liver_surface"},
      {2, outer, "skin_outer"}, {2, inner, "skin_inner"}, {2, rim, "skin_rim"}};
  for (const auto& [dim, tags, name] : groups)
    gmsh::model::setPhysicalName(dim, gmsh::model::addPhysicalGroup(dim, tags), name);
  gmsh::option::setNumber("Mesh.MeshSizeMax", 10);
  gmsh::model::mesh::generate(3);
  gmsh::write(path.string());
  return path.string();
}

TissueConfig user_tissue(const std::string& file) {
  TissueConfig t = liver_tissue();
  t.mesh.source = "gmsh";
  t.mesh.file = file;
  t.mesh.scale = 1e-3;
  return t;
}

TEST(LiverScene, AUsersMeshWithTheGroupNamesTakesTheSamePath) {
  const std::string file = write_user_msh();
  const TissueScene scene(user_tissue(file), liver_start());
  const TissueModel& m = scene.tissue();
  ASSERT_EQ(m.num_bodies(), 2);
  EXPECT_NEAR(m.mesh().total_volume(), 0.04 * 0.04 * 0.04 + 0.06 * 0.06 * 0.01, 1e-12);
  for (int i = m.first_node(0); i < m.first_node(1); ++i) EXPECT_LE(m.mesh().nodes[i].z(), 1e-12);
  for (int i = m.first_node(1); i < m.first_node(2); ++i) EXPECT_GE(m.mesh().nodes[i].z(), 0.010 - 1e-12);
  EXPECT_NEAR((scene.entry_point() - Vec3(0, 0, 0.020)).norm(), 0.0, 1e-12);
  for (int id : m.fixed_nodes()) {
    const Vec3& p = m.mesh().nodes[id];
    if (m.body_of_node(id) == 0) EXPECT_NEAR(p.y(), 0.020, 1e-12);               // the diaphragm face
    else EXPECT_NEAR(std::max(std::abs(p.x()), std::abs(p.y())), 0.030, 1e-12);  // the rim
  }
  std::filesystem::remove_all(temp_dir());
}

void expect_input_error_listing(const TissueConfig& t, const std::string& key_or_name, const std::string& listed) {
  try {
    const TissueScene scene(t, liver_start());
    FAIL() << "no error for " << key_or_name;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(key_or_name), std::string::npos) << what;
    EXPECT_NE(what.find(listed), std::string::npos) << what;
  }
}

TEST(LiverScene, MissingOrWrongGroupsAreInputErrorsListingWhatTheFileHas) {
  const std::string file = write_user_msh();
  TissueConfig t = user_tissue(file);
  t.mesh.volume = "lever";
  expect_input_error_listing(t, "'lever'", "liver, skin");
  t = user_tissue(file);
  t.skin.volume = "skn";
  expect_input_error_listing(t, "'skn'", "liver, skin");
  t = user_tissue(file);
  t.clamp = "diafragm";
  expect_input_error_listing(t, "diafragm", "diaphragm");
  t = user_tissue(file);
  t.skin.clamp = "rim";
  expect_input_error_listing(t, "rim", "skin_rim");
  t = user_tissue(file);
  t.skin.thickness = 0.01;  // a generated slab and a mesh skin at once
  expect_input_error_listing(t, "tissue.skin.volume", "exclude");
  std::filesystem::remove_all(temp_dir());
}

}  // namespace
}  // namespace needlesteer::scene
