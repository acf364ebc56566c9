#pragma once
// The per-trial state of an insertion: plain values, copyable. Copying it is a save, assigning
// it back a restore; it holds no model data and no solver workspace (that is Simulator's).
#include <Eigen/Core>
#include <vector>

#include "fem/beam_state.hpp"
#include "fem/tissue_state.hpp"
#include "mesh/tet_locator.hpp"

namespace needlesteer {

/// A shaft constraint point: a material point of the tissue held on the needle shaft.
struct ShaftPoint {
  TetLocation at;                          // material point (tet + barycentric weights)
  double created_at_depth = 0.0;           // m: inserted depth when it was created
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // warm start: (lateral 1, lateral 2, axial) N
};

struct SimState {
  TissueState tissue;
  BeamState needle;
  std::vector<ShaftPoint> shaft_points;  // entry point first, then every constraint_spacing
  bool punctured = false;
  double depth = 0.0;                    // m: inserted needle length (tip abscissa - entry abscissa)
  Eigen::Vector3d tip_force = Eigen::Vector3d::Zero();  // warm start of the tip block (N)
  double contact_force = 0.0;            // N: last surface contact force (before puncture)
  double t = 0.0;                        // s
  int step = 0;
};

}  // namespace needlesteer
