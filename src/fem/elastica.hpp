#pragma once
#include "core/layers.hpp"
// Independent large-deflection reference: the cantilever elastica with a tip load P normal to
// the undeformed axis (fixed direction). With theta(s) the slope angle (toward the load),
//   theta'' = -(P / EI) cos(theta),  theta(0) = 0,  theta'(L) = 0,
// solved by shooting on theta'(0) (RK4, bisection); tip coordinates by integrating
// x' = cos(theta), y' = sin(theta) with the same RK4 steps.
namespace needlesteer::fem {

struct ElasticaTip {
  double axial = 0;           // tip coordinate along the undeformed axis, x(L) / L
  double deflection = 0;      // tip displacement in the load direction, y(L) / L
  double tip_angle = 0;       // theta(L) (rad)
  double root_curvature = 0;  // theta'(0) L (the shooting unknown)
};

/// Tip of the elastica for the load parameter alpha = P L^2 / EI (in (0, 20]), with `steps`
/// RK4 steps along the beam. Throws InputError for alpha outside (0, 20].
ElasticaTip elastica_cantilever_tip(double alpha, int steps = 2000);

}  // namespace needlesteer::fem
