#include "sim/verification_insertion.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "fem/beam_model.hpp"
#include "fem/tissue_model.hpp"
#include "mesh/box_mesh.hpp"
#include "sim/simulator.hpp"
#include "sim/verification_insertion_bodies.hpp"

namespace needlesteer {

VerificationTable verify_insertion() {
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
  InsertionConfig insertion;  // Coulomb friction, 10 mm spacing
  auto model = SimModel::create(tissue, beam, sim, insertion, "x-");

  // The base pushed along +x at 5 mm/s from the tip 1 mm before the surface, 45 mm of travel.
  const double speed = 0.005, tip0 = -0.001;
  auto base = [&](int k) { return Pose{Vec3(tip0 + speed * sim.dt * k - needle.length, 0.0, 0.0), Mat3::Identity()}; };
  Simulator s(model);
  SimState state = s.initial_state(base(0));
  double lateral = 0.0, force_mid = 0.0, force_end = 0.0;
  const int steps = 450;
  for (int k = 1; k <= steps; ++k) {
    const StepReport r = s.step(state, base(k));
    const Vec3 tip = state.needle.tip();
    lateral = std::max(lateral, std::hypot(tip.y(), tip.z()));
    if (k == steps / 2) force_mid = r.insertion_force;
    force_end = r.insertion_force;
  }
  const double spacing = insertion.constraint_spacing;
  VerificationTable table;
  table.push_back({"insertion: straight, symmetric gel, max lateral tip deviation (m)", 0.0, lateral, 1e-5});
  table.push_back({"insertion: shaft points = 1 + floor(depth / spacing)", 1.0 + std::floor(state.depth / spacing),
                   static_cast<double>(state.shaft_points.size()), 0.0});
  table.push_back({"insertion: depth reached (m), 45 mm travel less the entry dent", 0.044, state.depth, 0.05});
  table.push_back({"insertion: force lost from 22 to 44 mm (N, friction on: none)", 0.0,
                   std::max(0.0, force_mid - force_end), 0.0});
  table.push_back({"insertion: insertion force positive (N, 0 when it is)", 0.0, std::min(0.0, force_mid), 0.0});
  add_skin_insertion_rows(table);
  return table;
}

}  // namespace needlesteer
