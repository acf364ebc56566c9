#pragma once
#include "core/layers.hpp"
// The implicit Euler system of the tissue ("MM" phase of a step) and its solves ("FE"). With
// several bodies (fem/tissue_model.hpp) it is their block-diagonal union: each body's block has
// its own alpha, beta (A = M_b (1 + h alpha_b) + h (h + beta_b) K_b), the solves are shared.
//
// SOFA's EulerImplicitSolver, linearized, one solve per step. With f the total force
// (elastic + external), K = -df/dx (co-rotational tangent, tissue_forces.hpp), lumped mass M,
// Rayleigh damping D = alpha M + beta K, step h:
//   M dv = h (f(x_{n+1}) - D v_{n+1}),  x_{n+1} = x_n + h v_{n+1},  v_{n+1} = v_n + dv
// linearized at x_n (f(x_{n+1}) ~ f(x_n) - h K (v_n + dv)):
//   A dv = b,  A = M (1 + h alpha) + h (h + beta) K,  b = h (f(x_n) - (alpha M + (h + beta) K) v_n).
// Fixed (Dirichlet) nodes follow a prescribed motion: their dv_c = (x_target - x_n)/h - v_n is
// known, so the free rows solve A_ff dv_f = b_f - A_fc dv_c = h f_f - h alpha M v_f
//   - h (h + beta) [K (v + dv_c)]_f   (the product taken over all DOFs, dv_c zero on free DOFs).
//
// The coupling (sim/) adds constraint forces F ((3n) N, applied over the step): they change dv
// by h A^-1 F and x_{n+1} by h^2 A^-1 F. apply_inverse() is that A^-1 (fixed rows zero).
//
// Factorization reuse: refactorizing every step costs more than the step budget (docs/performance.md#targets),
// so A0 (the last factorized A) is kept until `refactor_every` steps have passed or an element
// has rotated by more than `refactor_rotation_threshold` since; free motion then solves the
// CURRENT A by PCG preconditioned with A0^-1 (Zeng 2022), started from the last step's free
// motion, while apply_inverse() uses A0^-1:
// one consistent compliance operator for the Delassus W = H A0^-1 H^T and the correction within
// a step. factorization_count() changes exactly when A0 changes (so cached A0^-1 H^T columns can
// be reused until it does). refactor_every = 1 is the exact path (A0 = A every step).
//
// free_motion "factorized" skips the PCG: the free motion is A0^-1 b, the same operator as W and
// the correction, so a step costs one solve with the factor in use and A is assembled only when
// it is refactorized (a frozen-tangent implicit Euler step: b holds the exact co-rotational
// forces of x_n, so equilibria are unchanged; only the implicit tangent is that of A0, whose
// element rotations differ from the current ones by at most refactor_rotation_threshold).
//
// Background refactorization (refactor_lag > 0): a refactorization that falls due at step k
// factorizes A_k on another thread and switches it in at step k + refactor_lag, waiting for it
// there if it is not done. The switch step is fixed by the step count, never by the thread's
// timing, and the factor is a function of A_k alone, so a trial is bit-identical from run to run
// and whatever the number of cores: the factor in use is only refactor_lag steps staler. The first
// factorization is made in the step (there is nothing to solve with before it).
#include <Eigen/Core>
#include <future>
#include <memory>
#include <string>

#include "fem/sparse_solver.hpp"
#include "fem/tissue_forces.hpp"
#include "fem/tissue_model.hpp"
#include "fem/tissue_state.hpp"
#include "mesh/tet_locator.hpp"

namespace needlesteer::fem {

/// How the free motion is solved between refactorizations (see above).
enum class FreeMotionSolve { kPcg, kFactorized };

struct TissueSolverOptions {
  std::string backend = "auto";               // see sparse_backend_from_name
  int refactor_every = 50;                    // steps; 1 = exact (refactor every step)
  double refactor_rotation_threshold = 0.05;  // rad, largest element rotation change since A0
  double pcg_tolerance = 1e-10;               // relative residual |b - A dv| / |b|
  int pcg_max_iterations = 100;
  FreeMotionSolve free_motion = FreeMotionSolve::kPcg;  // see above
  int refactor_lag = 0;  // steps; > 0: refactorize in the background, switch in this many steps later
};

/// Diagnostics of the last assemble/solve, for the step record.
struct TissueSolveStats {
  bool refactorized = false;      // the factor in use changed in this step (made in it, or switched in)
  bool refactor_started = false;  // a background refactorization of this step's A began
  int pcg_iterations = 0;
  double pcg_relative_residual = 0;
  double max_rotation_change = 0;  // rad, since the factorization in use
};

class TissueSystem {
 public:
  TissueSystem(std::shared_ptr<const TissueModel> model, const TissueSolverOptions& options, double dt);
  ~TissueSystem();  // waits for a background refactorization
  TissueSystem(TissueSystem&&) noexcept;
  TissueSystem& operator=(TissueSystem&&) = delete;

  const TissueModel& model() const { return *model_; }
  double dt() const { return h_; }

  /// MM phase: rotations of state.x into state.rotations, assembly of A and b with gravity g
  /// (m/s^2) and an optional extra external force f_ext ((3n) N), refactorization if due.
  /// NumericalError on an inverted element, non-finite values or a failed factorization.
  void assemble(TissueState& state, const Vec3& gravity, const Eigen::VectorXd* f_ext = nullptr);

  /// Free motion: dv ((3n) m/s) solving A dv = b on the free DOFs, prescribed dv_c on the fixed
  /// DOFs. NumericalError when PCG does not reach the tolerance (the exact path never iterates).
  const Eigen::VectorXd& solve_free_motion();

  /// out = A0^-1 rhs for (3n x k) rhs (N); fixed rows of rhs are ignored, of out are zero.
  void apply_inverse(const Eigen::Ref<const Eigen::MatrixXd>& rhs, Eigen::Ref<Eigen::MatrixXd> out) const;
  /// The (3n x 3) block A0^-1 P^T of a material point (P: barycentric interpolation, 3 x 3n).
  Eigen::Matrix<double, Eigen::Dynamic, 3> point_compliance(const TetLocation& at) const;

  /// Ends the step with a velocity increment dv ((3n) m/s, free motion + corrections):
  /// v += dv, x += h v; fixed nodes land exactly on their targets.
  void integrate(TissueState& state, const Eigen::VectorXd& dv) const;

  /// Increments each time A0 (the factorization) changes.
  long factorization_count() const { return factorization_count_; }
  const TissueSolveStats& stats() const { return stats_; }
  /// The current system matrix A on the free DOFs ((3 n_free) square); with free_motion
  /// "factorized", the matrix of the factorization in use (A is assembled only to refactorize).
  const SparseMatrix& system_matrix() const { return A_; }
  /// The current right-hand side b ((3 n_free)).
  const Eigen::VectorXd& rhs() const { return b_; }

 private:
  /// A factorization computed on another thread (refactor_lag > 0), switched in at a fixed step.
  struct Background {
    SparseMatrix A;               // the matrix it factorizes (the free system of its step)
    std::vector<Mat3> rotations;  // that step's element rotations
    SparseSolver solver;          // its own solver (and CHOLMOD workspace)
    bool analyzed = false;        // the symbolic analysis, made once, on the thread
    int steps_left = 0;           // until it is switched in
    std::future<void> done;       // valid from its start until it is switched in
    explicit Background(SparseBackend backend) : solver(backend) {}
  };
  bool refactor_due(const TissueState& state);
  /// Factorizes A_ now (A_ holds this step's free system).
  void refactorize_now(const TissueState& state);
  /// Starts assembling and factorizing this step's free system on another thread.
  void start_background(const TissueState& state);
  /// Waits for the background factorization and makes it the factor in use.
  void switch_in_background();
  bool factorized_free_motion_ = false;
  void pcg(const Eigen::VectorXd& b, Eigen::VectorXd& x);

  std::shared_ptr<const TissueModel> model_;
  TissueSolverOptions options_;
  double h_;
  std::vector<BodyScales> scales_;  // per body: 1 + h alpha_b, h (h + beta_b)
  SparseMatrix A_;
  SparseSolver solver_;
  Eigen::VectorXd b_, dv_, dv_free_, f_, w_, kw_, gravity_full_;
  Eigen::VectorXd r_, z_, p_, q_;                // PCG scratch (3 n_free)
  mutable Eigen::MatrixXd rhs_free_, out_free_;  // apply_inverse scratch
  std::vector<Mat3> factor_rotations_;           // rotations at the last factorization
  long factorization_count_ = 0;
  int steps_since_factorization_ = 0;  // steps since the step whose A the factor in use (or the
                                       // one being made) factorizes
  bool factor_is_current_ = false;     // the factor in use is this step's A (made in this step)
  TissueSolveStats stats_;
  std::unique_ptr<Background> background_;  // last member: destroyed (waited for) first
};

}  // namespace needlesteer::fem
