#pragma once
#include "core/layers.hpp"
// The needle's immutable beam model (docs/model.md#needle): geometry, section, material, and the
// element matrices in the element frame. Built once per variant from NeedleConfig and shared
// read-only by all trials; the per-trial data is BeamState (fem/beam_state.hpp).
//
// Conventions used by all beam_* files:
//  - n nodes, n - 1 equal elements of rest length l0 = L / (n - 1). Node 0 is the base (clamped
//    to the robot end-effector), node n - 1 the tip. Rest shape: straight along the base frame's
//    local x axis, node i at abscissa s_i = i l0.
//  - 6 DOFs per node, world frame: [translation (m), rotation vector (rad)]; node i owns
//    DOFs 6i..6i+5. "Free" DOFs are those of nodes 1..n-1 (the base is prescribed): node i
//    owns free DOFs 6(i-1)..6(i-1)+5, 6(n-1) in all.
//  - Element-frame DOF order of the 12x12 matrices: [u_a (3), theta_a (3), u_b (3), theta_b (3)];
//    local x along the element, bending about local z in the x-y plane, about local y in x-z.
#include <Eigen/Core>

#include "fem/needle_config.hpp"

namespace needlesteer::fem {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat7 = Eigen::Matrix<double, 7, 7>;

enum class BeamTheory { kEulerBernoulli, kTimoshenko };
enum class BeamMassKind { kLumped, kConsistent };

/// Cross-section of a solid (inner radius 0) or hollow circular tube.
struct BeamSection {
  double area = 0;           // A (m^2)
  double inertia = 0;        // I = Iy = Iz, second moment of area (m^4)
  double polar_inertia = 0;  // J = 2 I, torsion constant of a circular tube (m^4)
  double shear_area = 0;     // k A, Cowper's shear coefficient for a (hollow) circle (m^2)
};

class BeamModel {
 public:
  /// Throws InputError for inconsistent input (inner radius >= outer radius, fewer than 2 nodes).
  explicit BeamModel(const NeedleConfig& config);

  int nodes() const { return nodes_; }
  int elements() const { return nodes_ - 1; }
  int dofs() const { return 6 * nodes_; }
  int free_dofs() const { return 6 * (nodes_ - 1); }
  double length() const { return length_; }               // L (m)
  double element_length() const { return l0_; }           // l0 (m)
  double abscissa(int node) const { return node * l0_; }  // s_i (m)

  const BeamSection& section() const { return section_; }
  double young_modulus() const { return E_; }                         // Pa
  double shear_modulus() const { return G_; }                         // Pa
  double density() const { return rho_; }                             // kg/m^3
  double bending_stiffness() const { return E_ * section_.inertia; }  // EI (N m^2)
  double axial_stiffness() const { return E_ * section_.area; }       // EA (N)
  double rayleigh_mass() const { return alpha_; }                     // 1/s
  double rayleigh_stiffness() const { return beta_; }                 // s
  BeamTheory theory() const { return theory_; }
  BeamMassKind mass_kind() const { return mass_kind_; }

  /// 12x12 element stiffness in the element frame (N/m, N, N m), Euler-Bernoulli or Timoshenko.
  const Mat12& local_stiffness() const { return k_local_; }
  /// 12x12 consistent element mass in the element frame, with rotary and torsional inertia.
  const Mat12& local_mass() const { return m_local_; }
  /// The 7x7 block of local_stiffness() on the co-rotational deformational DOFs
  /// [axial stretch u (m), theta_a (3, rad), theta_b (3, rad)] (node a's translation and node
  /// b's lateral translations are zero in the element frame by construction).
  const Mat7& deformational_stiffness() const { return k_def_; }

 private:
  int nodes_;
  double length_, l0_, E_, G_, rho_, alpha_, beta_;
  BeamTheory theory_;
  BeamMassKind mass_kind_;
  BeamSection section_;
  Mat12 k_local_, m_local_;
  Mat7 k_def_;
};

}  // namespace needlesteer::fem
