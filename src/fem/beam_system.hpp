#pragma once
#include "core/layers.hpp"
// One implicit-Euler step of the needle, in the pieces the coupling (sim/) calls, same form as
// the tissue's (SOFA's EulerImplicitSolver, K = -df/dx, Rayleigh alpha/beta):
//   A dv = b,  A = M (1 + h alpha) + h (h + beta) K,  b = h (f(x) - (alpha M + (h + beta) K) v),
// then v += dv, x += h v (rotations R <- exp(h omega) R).
// The base node is prescribed: over the step it moves from state.base to `base_end`, so its
// dv follows (dv_base = delta(base, base_end) / h - v_base) and is eliminated:
//   A_ff dv_f = b_f - A_fb dv_base.
// A force F (N) applied to the needle during the step adds h F to b (an impulse).
// "Same matrices, different needle-base pose": for a base end pose moved by a world increment
// d (6: m, rad), dv_f(base_end + d) = dv_f(base_end) + G d with G = -A_ff^-1 A_fb / h.
#include <Eigen/Core>

#include "core/pose.hpp"
#include "fem/beam_forces.hpp"
#include "fem/beam_model.hpp"
#include "fem/beam_state.hpp"
#include "fem/block_tridiagonal.hpp"

namespace needlesteer::fem {

class BeamSystem {
 public:
  /// Preallocates every matrix for `model` (which must outlive the system).
  explicit BeamSystem(const BeamModel& model);

  /// MM phase: assembles M, K (material tangent) and A, b at `state` for a step `h` (s) with the
  /// base ending at `base_end`, factorizes A_ff (block-tridiagonal Cholesky) and solves the free motion; with
  /// `base_response`, also G (six more solves, 1% of a gel step: only a step finished at other
  /// base poses than `base_end` needs it). Throws NumericalError if A_ff is not positive
  /// definite or anything is not finite.
  void assemble(const BeamState& state, double h, const Pose& base_end, bool base_response = true);

  int free_dofs() const { return static_cast<int>(rhs_.size()); }
  double step() const { return h_; }
  /// A_ff (free DOFs, kg and kg m^2 units per DOF).
  const Eigen::MatrixXd& matrix() const { return a_ff_; }
  /// b_f - A_fb dv_base (free DOFs).
  const Eigen::VectorXd& rhs() const { return rhs_; }
  /// dv_base (6): the prescribed base velocity increment [m/s, rad/s].
  const Vec6& base_dv() const { return base_dv_; }
  /// The free motion dv_f = A_ff^-1 rhs (free DOFs) computed by assemble().
  const Eigen::VectorXd& free_dv() const { return free_dv_; }
  /// G (free DOFs x 6): response of dv_f to a unit world increment of the base end pose
  /// (columns: translation x, y, z (per m), rotation x, y, z (per rad)). Only after an
  /// assemble() with base_response (the default).
  const Eigen::Matrix<double, Eigen::Dynamic, 6>& base_response() const;
  bool has_base_response() const { return has_g_; }

  /// x <- A_ff^-1 x in place, one or many right-hand sides (free DOFs rows).
  void solve_in_place(Eigen::Ref<Eigen::VectorXd> x) const;
  void solve_in_place(Eigen::Ref<Eigen::MatrixXd> X) const;
  /// Exact-match overloads, so plain vectors and matrices do not make the Ref overloads ambiguous.
  void solve_in_place(Eigen::VectorXd& x) const { solve_in_place(Eigen::Ref<Eigen::VectorXd>(x)); }
  void solve_in_place(Eigen::MatrixXd& X) const { solve_in_place(Eigen::Ref<Eigen::MatrixXd>(X)); }

  /// Completes the step: v_f += dv_f, base velocity from the prescribed motion, then positions
  /// and rotations advanced by h v; the base lands exactly on base_end. `dv_free` is the final
  /// (free motion + correction) velocity increment of the free DOFs.
  void apply(BeamState& state, const Eigen::Ref<const Eigen::VectorXd>& dv_free) const;

 private:
  const BeamModel* model_;
  double h_ = 0;
  Pose base_end_;
  Eigen::MatrixXd m_, k_, a_, a_ff_;
  Eigen::VectorXd f_, b_, rhs_, free_dv_, scratch_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> g_;
  bool has_g_ = false;
  Vec6 base_dv_ = Vec6::Zero();
  BlockTridiagonalCholesky factor_;  // of A_ff (block tridiagonal: each element couples two nodes)
};

/// Integrates a solved step: the base velocity from its motion to `base_end` over h, the free
/// velocities incremented by dv_free, positions and rotations advanced (R <- exp(h w) R), frames
/// updated. BeamSystem::apply is this with the base pose the system was assembled for; the
/// coupling also calls it with other base end poses (several finish() per prepared step).
/// Throws NumericalError on a non-finite dv_free.
void advance_beam(const BeamModel& model, double h, BeamState& state, const Eigen::Ref<const Eigen::VectorXd>& dv_free,
                  const Pose& base_end);

}  // namespace needlesteer::fem
