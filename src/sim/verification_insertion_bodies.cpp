#include "sim/verification_insertion_bodies.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "fem/beam_model.hpp"
#include "fem/tissue_model.hpp"
#include "mesh/box_mesh.hpp"
#include "sim/simulator.hpp"

namespace needlesteer::sim {
namespace {

constexpr double kSkinOuter = -0.013, kSkinInner = -0.005;  // m: x of the skin's faces; the gel starts at 0

// 4 x 4 cells across, even and split mirrored: the axis lies on both mirror planes.
TetMesh box(double x0, double length, int cells_x) {
  return make_box_mesh({.size = Vec3(length, 0.04, 0.04),
                        .origin = Vec3(x0, -0.02, -0.02),
                        .cells_x = cells_x,
                        .cells_y = 4,
                        .cells_z = 4,
                        .split = "mirrored"});
}

std::vector<int> rim(const TetMesh& m) {
  std::vector<int> ids;
  for (const char* f : {"y-", "y+", "z-", "z+"}) {
    const std::vector<int> side = m.nodes_with_tag(f);
    ids.insert(ids.end(), side.begin(), side.end());
  }
  return ids;
}

}  // namespace

std::shared_ptr<const SimModel> skin_gap_gel_model(const InsertionConfig& insertion, const SimConfig& sim) {
  TetMesh gel = box(0.0, 0.06, 8), skin = box(kSkinOuter, kSkinInner - kSkinOuter, 2);
  std::vector<int> gel_fixed = gel.nodes_with_tag("x+"), skin_fixed = rim(skin);
  TissueMaterial skin_material;
  skin_material.young_modulus = 20e3;
  skin_material.poisson_ratio = 0.3;
  std::vector<TissueBody> bodies(2);
  bodies[0] = {std::move(gel), TissueMaterial{}, std::move(gel_fixed)};
  bodies[1] = {std::move(skin), skin_material, std::move(skin_fixed)};
  auto tissue = std::make_shared<const TissueModel>(std::move(bodies));
  NeedleConfig needle;
  needle.length = 0.1;
  auto beam = std::make_shared<const BeamModel>(needle);
  return SimModel::create(tissue, beam, sim, insertion, "x-");
}

SkinInsertionStats run_skin_insertion(const InsertionConfig& insertion, const SimConfig& sim_config) {
  const auto model = skin_gap_gel_model(insertion, sim_config);
  const TissueModel* tissue = &model->tissue();
  const SimConfig& sim = model->sim();
  const double needle_length = model->needle().length();

  // The base pushed along +x at 5 mm/s from the tip 1 mm before the skin, 50 mm of travel.
  const double speed = 0.005, tip0 = kSkinOuter - 0.001;
  auto base = [&](int k) { return Pose{Vec3(tip0 + speed * sim.dt * k - needle_length, 0.0, 0.0), Mat3::Identity()}; };
  Simulator s(model);
  SimState state = s.initial_state(base(0));
  SkinInsertionStats st;
  double gap_depth_lo = 1e300, gap_depth_hi = -1e300;
  const int steps = 500;
  // Axial Coulomb bound of the shaft points without lateral force (0 without friction): each
  // point's grip is shaft_grip times the shaft length it stands for (its spacing).
  const bool coulomb = insertion.friction == ShaftFriction::kCoulomb;
  auto grips = [&](const std::vector<ShaftPoint>& points, int body) {
    double sum = 0.0;
    for (const ShaftPoint& p : points)
      if (body < 0 || tissue->body_of_tet(p.at.tet) == body) sum += coulomb ? insertion.shaft_grip * p.spacing : 0.0;
    return sum;
  };
  for (int k = 1; k <= steps; ++k) {
    const int tip_body_before = state.tip_body;
    const double grip_before = grips(state.shaft_points, -1);
    const StepReport r = s.step(state, base(k));
    st.punctures += r.punctured_now ? 1 : 0;
    const Vec3 tip = state.needle.tip();
    st.lateral = std::max(st.lateral, std::hypot(tip.y(), tip.z()));
    // In the gap: free before and after the step, not touching the gel yet.
    if (state.punctured && tip_body_before < 0 && state.tip_body < 0 && !(r.contact_force > 0.0)) {
      ++st.gap_steps;
      st.skin_points = static_cast<int>(state.shaft_points.size());
      st.gap_force = std::max(st.gap_force, std::abs(r.insertion_force));
      // Sliding: every shaft point (the skin's entry point) at its bound, nothing else acts.
      if (grip_before > 0)
        st.gap_ratio_err = std::max(st.gap_ratio_err, std::abs(r.insertion_force / grip_before - 1.0));
      gap_depth_lo = std::min(gap_depth_lo, state.depth);
      gap_depth_hi = std::max(gap_depth_hi, state.depth);
      st.gap_x_lo = std::min(st.gap_x_lo, tip.x());
      st.gap_x_hi = std::max(st.gap_x_hi, tip.x());
    }
    if (state.tip_body >= 0 && !r.punctured_now && state.depth > 0.002)
      st.min_tissue_force = std::min(st.min_tissue_force, r.insertion_force);
    // Tip inside a body through the step: the cutting force plus every shaft point's bound.
    if (tip_body_before >= 0 && state.tip_body >= 0 && !r.punctured_now) {
      const double expected = insertion.cutting_force + grip_before;
      st.tissue_force_err = std::max(st.tissue_force_err, std::abs(r.insertion_force - expected) / expected);
      ++st.tissue_steps;
    }
  }

  // Where each shaft point is: rest x inside the skin or the gel, in the body of its tet.
  const Eigen::VectorXd& X0 = tissue->rest_positions();
  for (const ShaftPoint& p : state.shaft_points) {
    const double x = p.at.point(tissue->mesh().tets, X0).x();
    const int body = tissue->body_of_tet(p.at.tet);
    const bool skin_x = x >= kSkinOuter - 1e-9 && x <= kSkinInner + 1e-9, gel_x = x >= -1e-9;
    st.wrong_body += (body == 1 && !skin_x) || (body == 0 && !gel_x) ? 1 : 0;
    st.in_gap += p.created_at_depth > gap_depth_lo && p.created_at_depth < gap_depth_hi ? 1 : 0;
    st.gel_points += body == 0 ? 1 : 0;
  }
  st.depth = state.depth;
  st.friction_bound = grips(state.shaft_points, 1);
  st.gel_spacing = model->shaft_spacing(0);  // body 0's tets are the gel's, all of one volume
  return st;
}

void add_skin_insertion_rows(VerificationTable& table, const SimConfig& sim) {
  const InsertionConfig insertion;  // Coulomb friction, 10 mm spacing
  const SkinInsertionStats st = run_skin_insertion(insertion, sim);
  const double spacing = st.gel_spacing;
  table.push_back({"insertion, skin + gap + gel: puncture events", 2.0, static_cast<double>(st.punctures), 0.0});
  // The skin tents with the cutting force until the tip leaves it (about 3 mm here), so the tip
  // is free over the rest of the gap only: at least 10 steps of 0.1 mm.
  table.push_back({"insertion, skin + gap + gel: steps with the tip free in the gap, short of 10", 0.0,
                   static_cast<double>(std::max(0, 10 - st.gap_steps)), 0.0});
  table.push_back({"insertion, skin + gap + gel: free tip outside the gap x in [-5, 0] mm (m)", 0.0,
                   std::max({0.0, kSkinInner - st.gap_x_lo, st.gap_x_hi}), 1e-6});
  table.push_back(
      {"insertion, skin + gap + gel: shaft points made in the gap", 0.0, static_cast<double>(st.in_gap), 0.0});
  table.push_back(
      {"insertion, skin + gap + gel: shaft points outside their body", 0.0, static_cast<double>(st.wrong_body), 0.0});
  table.push_back({"insertion, skin + gap + gel: skin shaft points (its entry; 8 mm < spacing)", 1.0,
                   static_cast<double>(st.skin_points), 0.0});
  table.push_back({"insertion, skin + gap + gel: gel shaft points = floor(depth / spacing)",
                   std::floor(st.depth / spacing), static_cast<double>(st.gel_points), 0.0});
  table.push_back({"insertion, skin + gap + gel: max lateral tip deviation (m)", 0.0, st.lateral, 1e-5});
  // Tip inside either body: the axial force is the cutting force plus each shaft point's
  // Coulomb bound (lateral forces ~0 by symmetry). 404 steps sample it; fewer than 300 (the
  // tip never got in) fails the row.
  table.push_back(
      {"insertion, skin + gap + gel: force = cutting + shaft points x grip x spacing, tip inside, max rel. err.", 0.0,
       st.tissue_steps >= 300 ? st.tissue_force_err : 1.0, 1e-12});
  // No tip constraint in the gap: what holds the needle back is the skin points' friction, and
  // while the needle slides through the skin it is exactly at the Coulomb bound shaft_grip x spacing each.
  table.push_back({"insertion, skin + gap + gel: |force| in the gap / skin friction bound (sliding: 1)", 1.0,
                   st.gap_steps > 0 ? 1.0 + st.gap_ratio_err : 0.0, 1e-12});
}

}  // namespace needlesteer::sim
