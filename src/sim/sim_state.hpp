#pragma once
#include "core/layers.hpp"
// The per-trial state of an insertion: plain values, copyable. Copying it is a save, assigning
// it back a restore; it holds no model data and no solver workspace (that is Simulator's).
#include <Eigen/Core>
#include <vector>

#include "fem/beam_state.hpp"
#include "fem/tissue_state.hpp"
#include "mesh/tet_locator.hpp"

namespace needlesteer::sim {

/// A shaft constraint point: a material point of the tissue held on the needle shaft.
struct ShaftPoint {
  TetLocation at;                 // material point (tet + barycentric weights)
  double created_at_depth = 0.0;  // m: inserted depth when it was created
  // m: the depth on the points' grid this point was made for; the next point is made at
  // grid_depth + spacing. A body's entry point (puncture) takes the last grid depth already passed.
  double grid_depth = 0.0;
  // m: depth to the next point, the shaft length this point stands for (its grip and viscous
  // friction): SimModel::shaft_spacing of its tet.
  double spacing = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // warm start: (lateral 1, lateral 2, axial) N
};

struct SimState {
  TissueState tissue;
  BeamState needle;
  // The first entry point first, then in creation order: every spacing of depth while
  // the tip is inside a body, and each later body's entry (puncture) point. A body the needle
  // passes through is one that holds a shaft point.
  std::vector<ShaftPoint> shaft_points;
  bool punctured = false;                               // the first body's surface has been punctured
  int tip_body = -1;                                    // body containing the tip (tip constraint), -1: free space
  double depth = 0.0;                                   // m: inserted needle length from the first entry point
  Eigen::Vector3d tip_force = Eigen::Vector3d::Zero();  // warm start of the tip block (N)
  double contact_force = 0.0;                           // N: last surface contact force (before puncture)
  double t = 0.0;                                       // s
  int step = 0;
};

}  // namespace needlesteer::sim
