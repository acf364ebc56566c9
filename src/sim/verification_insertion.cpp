#include "sim/verification_insertion.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "fem/beam_model.hpp"
#include "fem/tissue_model.hpp"
#include "fem/tissue_state.hpp"
#include "fem/tissue_static.hpp"
#include "mesh/box_mesh.hpp"
#include "sim/simulator.hpp"
#include "sim/verification_insertion_bodies.hpp"

namespace needlesteer::sim {
namespace {

void add_point_force(const TissueModel& tissue, const TetLocation& at, const Vec3& f, Eigen::VectorXd& f_ext) {
  const Tet& tet = tissue.mesh().tets[at.tet];
  for (int k = 0; k < 4; ++k) f_ext.segment<3>(3 * tet[k]) += at.bary[k] * f;
}

}  // namespace

VerificationTable verify_insertion(FreeMotion free_motion) {
  // A 6 x 4 x 4 cm gel, entry face x = 0 centred on the axis, far face clamped; 8 x 4 x 4 cells
  // so the entry point is a mesh node on both mirror planes.
  MeshConfig mesh;
  mesh.size = Vec3(0.06, 0.04, 0.04);
  mesh.origin = Vec3(0.0, -0.02, -0.02);
  mesh.cells_x = 8;
  mesh.cells_y = 4;
  mesh.cells_z = 4;
  mesh.split = "mirrored";
  TetMesh m = make_box_mesh(mesh);
  const std::vector<int> fixed = m.nodes_with_tag("x+");
  auto tissue = std::make_shared<const TissueModel>(std::move(m), TissueMaterial{}, fixed);
  NeedleConfig needle;
  needle.length = 0.1;
  auto beam = std::make_shared<const BeamModel>(needle);
  SimConfig sim;
  sim.free_motion = free_motion;
  InsertionConfig insertion;  // Coulomb friction, 10 mm spacing
  auto model = SimModel::create(tissue, beam, sim, insertion, "x-");

  // The base pushed along +x at 5 mm/s from the tip 1 mm before the surface, 45 mm of travel.
  const double speed = 0.005, tip0 = -0.001;
  auto base = [&](int k) { return Pose{Vec3(tip0 + speed * sim.dt * k - needle.length, 0.0, 0.0), Mat3::Identity()}; };
  Simulator s(model);
  SimState state = s.initial_state(base(0));
  // Every tet of the box has one volume, so every shaft point the same spacing (and grip).
  const double spacing = model->shaft_spacing(0), grip = insertion.shaft_grip * spacing;
  double lateral = 0.0, force_err = 0.0, force_end = 0.0;
  int force_samples = 0;
  const int steps = 450;
  for (int k = 1; k <= steps; ++k) {
    // The constraint set of this step: the tip's (cutting) row when the tip is inside, one
    // Coulomb block per shaft point. While the needle slides each is at its bound: the cutting
    // force, and shaft_grip * spacing + mu |lateral| (lateral ~0 by symmetry).
    const bool inside = state.tip_body >= 0;
    const double expected = insertion.cutting_force + grip * static_cast<double>(state.shaft_points.size());
    const StepReport r = s.step(state, base(k));
    const Vec3 tip = state.needle.tip();
    lateral = std::max(lateral, std::hypot(tip.y(), tip.z()));
    if (inside && !r.punctured_now) {
      force_err = std::max(force_err, std::abs(r.insertion_force - expected) / expected);
      ++force_samples;
    }
    force_end = r.insertion_force;
  }

  // Independent estimate of where the entry point is: a static solve of the tissue alone under
  // the forces the insertion model says the needle applies (the cutting force at the tip's
  // material point, shaft_grip * spacing at each shaft point, all along +x), instead of the
  // coupled dynamic simulation. The tissue lags the tip's load, which moves at the insertion
  // speed, by beta + dt: stiffness-proportional damping (beta K u') delays the response to a
  // load moving at constant speed by beta exactly (also under implicit Euler), and the tip's
  // material point is located at the start of each step and held through it. So the tip's load
  // goes where the tip was beta + dt ago: its material point X solves X + u(X) = tip (fixed
  // point), less (beta + dt) x speed. Measured: without the lag the static drag is 3.6% short,
  // with beta alone 0.65%, both halving with the speed; with beta + dt, 5.6e-4.
  const TissueModel& t = model->tissue();
  const TetLocator& locator = model->rest_locator();
  const auto& tets = t.mesh().tets;
  const Vec3 tip_end = state.needle.tip();
  const double lag = (t.material().rayleigh_stiffness + sim.dt) * speed;
  Vec3 tip_material = tip_end;
  TissueState st = TissueState::at_rest(t);
  // Never punctured (no entry point): the rows below fail.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int it = 0; it < 4 && !state.shaft_points.empty(); ++it) {
    Eigen::VectorXd f_ext = Eigen::VectorXd::Zero(t.num_dofs());
    for (const ShaftPoint& p : state.shaft_points) add_point_force(t, p.at, grip * Vec3::UnitX(), f_ext);
    const TetLocation tip_at = locator.locate_nearest(tip_material);
    add_point_force(t, locator.locate_nearest(tip_material - lag * Vec3::UnitX()),
                    insertion.cutting_force * Vec3::UnitX(), f_ext);
    st = TissueState::at_rest(t);
    TissueStaticOptions opt;
    opt.tolerance = 1e-12;
    if (!solve_static(t, st, f_ext, opt).converged)
      throw NumericalError("insertion verification: static solve did not converge");
    tip_material = tip_end - (tip_at.point(tets, st.x) - tip_at.point(tets, t.rest_positions()));
  }
  const TetLocation entry = state.shaft_points.empty() ? TetLocation{} : state.shaft_points.front().at;
  const double entry_x = entry.tet >= 0 ? entry.point(tets, t.rest_positions()).x() : nan;
  const double drag_static = entry.tet >= 0 ? entry.point(tets, st.x).x() - entry_x : nan;
  const double drag_sim = entry.tet >= 0 ? entry.point(tets, state.tissue.x).x() - entry_x : nan;
  // The tip where the base put it, less the needle's axial compression by the insertion force
  // (at most F L / EA, 1e-7 m here).
  const double tip_kinematic = base(steps).p.x() + needle.length - force_end * needle.length / beam->axial_stiffness();
  const double depth_static = tip_kinematic - (entry_x + drag_static);
  VerificationTable table;
  table.push_back({"insertion: straight, symmetric gel, max lateral tip deviation (m)", 0.0, lateral, 1e-5});
  table.push_back({"insertion: shaft points = 1 + floor(depth / spacing)", 1.0 + std::floor(state.depth / spacing),
                   static_cast<double>(state.shaft_points.size()), 0.0});
  // 418 steps with the tip inside; none (the tip never got in) fails the row.
  table.push_back({"insertion: force = cutting + shaft points x grip x spacing, max rel. err. over the steps inside",
                   0.0, force_samples >= 400 ? force_err : 1.0, 1e-12});
  table.push_back({"insertion: entry point drag (m) vs static tissue under those forces, lagged beta + dt", drag_static,
                   drag_sim, 5e-3});
  table.push_back(
      {"insertion: depth (m) = kinematic tip - F L / EA - (entry + static drag)", depth_static, state.depth, 3e-5});
  add_skin_insertion_rows(table, sim);
  return table;
}

}  // namespace needlesteer::sim
