#pragma once
#include "test_namespaces.hpp"
// A small gel box (x- entry face, clamped on x+) and a short needle along +x, for sim tests.
#include <memory>

#include "fem/beam_model.hpp"
#include "fem/tissue_model.hpp"
#include "mesh/box_mesh.hpp"
#include "sim/simulator.hpp"

namespace needlesteer::test {

struct SmallInsertion {
  SimConfig sim;
  InsertionConfig insertion;
  TissueMaterial material;
  MeshConfig mesh;
  NeedleConfig needle;

  SmallInsertion() {
    mesh.size = Vec3(0.05, 0.03, 0.03);
    mesh.origin = Vec3(0.0, -0.015, -0.015);
    mesh.cells_x = 5;
    mesh.cells_y = 4;  // even, and the default mirrored split: the axis lies on two mirror planes
    mesh.cells_z = 4;
    needle.length = 0.08;
    needle.nodes = 9;
    sim.refactor_every = 1;
  }

  std::shared_ptr<const SimModel> model() const {
    TetMesh m = make_box_mesh(mesh);
    const std::vector<int> fixed = m.nodes_with_tag("x+");
    auto tissue = std::make_shared<const TissueModel>(std::move(m), material, fixed);
    auto beam = std::make_shared<const BeamModel>(needle);
    return SimModel::create(tissue, beam, sim, insertion, "x-");
  }

  /// Needle base pose with the tip at (tip_x, 0, 0), axis +x.
  Pose base_for_tip(double tip_x) const { return {Vec3(tip_x - needle.length, 0.0, 0.0), Mat3::Identity()}; }
};

}  // namespace needlesteer::test
