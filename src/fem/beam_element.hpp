#pragma once
#include "core/layers.hpp"
// The co-rotational 3D beam element (Battini & Pacoste 2002 element frame, Crisfield style).
// Element frame: e1 along the chord xb - xa; e2, e3 from q = (R_a y + R_b y) / 2 (y = node-frame
// y axis): e3 = e1 x q / |e1 x q|, e2 = e3 x e1. Deformational DOFs d (7): axial stretch
// u = l - l0 and the node rotations relative to the frame, theta = log(Re^T R_node). They are
// invariant under rigid motions, so a rigidly moved beam has exactly zero elastic force.
// Elastic energy E = 1/2 d^T K_d d; internal force f = -B^T K_d d with B = dd/dp (7 x 12).
// Element DOF increments p (12, world): [dx_a, dr_a, dx_b, dr_b], rotations as R <- exp(dr) R.
#include <Eigen/Core>

#include "core/pose.hpp"
#include "fem/beam_model.hpp"
#include "fem/beam_state.hpp"

namespace needlesteer::fem {

using Mat7x12 = Eigen::Matrix<double, 7, 12>;
using Mat3x12 = Eigen::Matrix<double, 3, 12>;

/// The frame of the element with nodes (xa, Ra), (xb, Rb). Throws NumericalError if the element
/// collapsed (zero chord) or twisted so far that q is parallel to the chord.
ElementFrame element_frame(const Vec3& xa, const Mat3& Ra, const Vec3& xb, const Mat3& Rb, double l0);

/// Derivatives of the element frame for small increments p (12):
///  spin (3 x 12, world): the frame's rotation increment, dRe = [spin p]x Re;
///  B (7 x 12): the deformational DOFs' increments [du, dtheta_a, dtheta_b].
struct ElementJacobians {
  Mat3x12 spin;
  Mat7x12 B;
};
ElementJacobians element_jacobians(const ElementFrame& frame, const Mat3& Ra, const Mat3& Rb);

/// Deformational DOFs d (7) of a frame: [l - l0, theta_a, theta_b].
Eigen::Matrix<double, 7, 1> deformation(const ElementFrame& frame, double l0);

/// Elastic force on the element's 12 DOFs (N, N m, world): -B^T K_d d.
Vec12 element_force(const BeamModel& model, const ElementFrame& frame, const ElementJacobians& jac);

/// Inverse of the left Jacobian of SO(3): d(log R) = Jl^-1(theta) w for R <- exp(w) R.
Mat3 so3_left_jacobian_inverse(const Vec3& theta);

}  // namespace needlesteer::fem
