#pragma once
#include "core/layers.hpp"
// Assembled beam quantities on all 6n DOFs (world frame, DOF order of fem/beam_model.hpp).
#include <Eigen/Core>

#include "fem/beam_model.hpp"
#include "fem/beam_state.hpp"

namespace needlesteer::fem {

/// How the tangent stiffness is formed.
enum class BeamTangent {
  /// Rotated material stiffness B^T K_d B (SOFA BeamFEMForceField's T^T K_l T, with the
  /// co-rotational projector): symmetric positive semi-definite; used by the dynamic step.
  kMaterial,
  /// Consistent tangent -df/dq including the geometric part, by central differences of the
  /// exact element force per element (12 perturbations each); used by the static Newton solver.
  kConsistent,
};

/// Elastic energy E = sum_e 1/2 d_e^T K_d d_e (J); f = -dE/dq.
double beam_elastic_energy(const BeamModel& model, const BeamState& state);
/// Elastic internal force f(x) (6n): N on translations, N m on rotations, world frame.
void beam_internal_force(const BeamModel& model, const BeamState& state, Eigen::VectorXd& f);
/// Tangent stiffness K ~ -df/dq (6n x 6n). `K` is resized if needed and overwritten.
void beam_stiffness(const BeamModel& model, const BeamState& state, BeamTangent kind, Eigen::MatrixXd& K);
/// Mass matrix M (6n x 6n, kg and kg m^2), world frame: lumped (diagonal translational mass,
/// rotational inertia rotated by the node frames) or consistent (rotated by the element frames).
void beam_mass(const BeamModel& model, const BeamState& state, Eigen::MatrixXd& M);

/// Force and moment (about node 0) that the clamp exerts on the needle to hold it in static
/// equilibrium with its elastic deformation: -f_int at node 0. World frame, [N, N m].
/// Its negative is the load the needle puts on the robot.
Vec6 base_wrench(const BeamModel& model, const BeamState& state);

}  // namespace needlesteer::fem
