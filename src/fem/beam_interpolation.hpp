#pragma once
#include "core/layers.hpp"
// Points on the needle's centreline for the needle-tissue coupling (docs/model.md#coupling): the point
// and tangent at a rest abscissa s in [0, L] (0 at the base), its Jacobian with respect to the
// node DOFs, and the projection of a world point onto the needle.
// Inside element e (xi = (s - s_e) / l0 in [0, 1]) the centreline in the element frame is
//   (xi l, l (N2 theta_az + N4 theta_bz), -l (N2 theta_ay + N4 theta_by)),
// N2 = xi - 2 xi^2 + xi^3, N4 = xi^3 - xi^2 (cubic Hermite with zero end offsets), mapped to
// the world by p = x_a + Re (.). It passes through both nodes exactly.
#include <Eigen/Core>

#include "fem/beam_model.hpp"
#include "fem/beam_state.hpp"

namespace needlesteer::fem {

struct BeamPoint {
  Vec3 position = Vec3::Zero();  // p(s), world (m)
  Vec3 tangent = Vec3::UnitX();  // unit dp/ds direction, world
  int element = 0;               // element holding s
  double xi = 0;                 // local coordinate in [0, 1]
};

/// Point and tangent at rest abscissa s (clamped to [0, L]).
BeamPoint beam_point(const BeamModel& model, const BeamState& state, double s);

/// dp(s)/dq restricted to the element's two nodes: J (3 x 12) on the DOFs
/// [dx_a, dr_a, dx_b, dr_b] of nodes `node_a` and node_a + 1 (world, m/m and m/rad).
struct BeamPointJacobian {
  int node_a = 0;
  Eigen::Matrix<double, 3, 12> J = Eigen::Matrix<double, 3, 12>::Zero();

  /// Adds this Jacobian into a (3 x free DOFs) block (the base node's columns are dropped).
  void add_to_free(Eigen::Ref<Eigen::MatrixXd> H) const;
  /// Adds this Jacobian into a (3 x 6n) block over all DOFs.
  void add_to_full(Eigen::Ref<Eigen::MatrixXd> H) const;
};
BeamPointJacobian beam_point_jacobian(const BeamModel& model, const BeamState& state, double s);
/// Dense (3 x free DOFs) form of beam_point_jacobian.
Eigen::Matrix<double, 3, Eigen::Dynamic> beam_point_jacobian_free(const BeamModel& model, const BeamState& state,
                                                                  double s);

/// Rest abscissa s in [0, L] of the centreline point closest to `y` (global over all elements,
/// continuous across element ends; ties go to the smaller s). Accurate to about 1e-12 L.
double project_onto_beam(const BeamModel& model, const BeamState& state, const Vec3& y);

}  // namespace needlesteer::fem
