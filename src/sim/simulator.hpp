#pragma once
#include "core/layers.hpp"
// One simulation step of the needle insertion (paper eq. 1-4, docs/design.md#the-step-pipeline), in two calls:
//
//   Simulator sim(model);                      // per-trial workspace (systems, caches, scratch)
//   SimState s = sim.initial_state(base);      // tissue at rest, needle at `base`
//   sim.set_clamp_pose(s, clamp_pose);         // prescribed motion of the clamped tissue nodes
//   sim.prepare(s, base_end);                  // MM + the constraint-space operators
//   StepReport r = sim.finish(s, base_end, next);   // free motion, PGS, correction -> next
//   // or simply: sim.step(s, base_end) (= prepare + finish in place)
//
// finish() may be called many times after one prepare() with different base end poses (the
// iso-constraint controller's 12 perturbed steps): it only recomputes the needle free motion
// through its base-response columns G, the free gaps, the PGS and the correction.
//
// Scaling: with implicit Euler a constraint force lambda (N) applied over the step enters
// A dv = b + h H^T lambda, so the position-level Delassus operator is W = h^2 H A^-1 H^T (m/N)
// and the correction x = x_free + h^2 A^-1 H^T lambda.
//
// Sign: each constraint row has a world direction d and gap g = d . (p_needle - p_tissue); its
// force lambda acts as +lambda d on the needle and -lambda d on the tissue.
//
// Several tissue bodies (fem/tissue_model.hpp): while the tip is in free space (before the first
// puncture, or between bodies) it may contact the entry surface of a body the needle has not
// entered yet; puncturing it makes the contact point a shaft point and puts the tip inside that
// body (tip constraint). When the tip leaves a body it is free again; shaft points are made only
// while it is inside one.
//
// Divergence (NaN/Inf, inverted element, failed factorization or PCG) throws NumericalError.
// Save/restore: copy SimState. A continuation from a restored state is bit-identical when the
// tissue refactorizes every step (refactor_every = 1); with factorization reuse it differs within
// the PCG tolerance (the reused factorization is workspace, not state).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/pose.hpp"
#include "fem/beam_interpolation.hpp"
#include "fem/beam_system.hpp"
#include "fem/tissue_system.hpp"
#include "sim/constraint_problem.hpp"
#include "sim/gauss_seidel.hpp"
#include "sim/sim_model.hpp"
#include "sim/sim_state.hpp"
#include "sim/step_linearization.hpp"

namespace needlesteer::sim {

/// Diagnostics and outputs of one step.
struct StepReport {
  double mm_ms = 0.0;  // mechanical matrices: rotations, assembly, factorization
  double fe_ms = 0.0;  // free motion, constraints and W, PGS, correction
  // Tissue solver work of the step (fem/tissue_system.hpp): a refactorization, the free motion's
  // PCG iterations (each one triangular solve pair), the compliance columns computed (3 solves per
  // material point or tip node whose cached columns belong to an older factorization).
  bool refactorized = false;
  int pcg_iterations = 0;
  int compliance_points = 0;
  int n_constraints = 0;  // constraint rows
  int n_points = 0;       // constraint points (contact or tip + shaft points)
  int solver_iterations = 0;
  double solver_residual = 0.0;
  bool solver_converged = true;
  bool set_held = false;           // ConstraintSet::kHoldSet was asked and the held solve gave the forces
  Vec3 base_force = Vec3::Zero();  // N: total force of the tissue on the needle (reaches the base)
  double insertion_force = 0.0;    // N: -base_force . (base axis): > 0 when the tissue resists
  double contact_force = 0.0;      // N: tip-surface contact force (before puncture)
  bool punctured_now = false;      // the surface was punctured in this step
};

enum class ConstraintPointKind { kContact, kTip, kShaft };

/// A constraint point of the current step, world positions (for VTU export and tests).
struct ConstraintPointView {
  ConstraintPointKind kind;
  Vec3 tissue_point;  // m, material point on the tissue
  Vec3 needle_point;  // m, its partner on the needle
  int rows = 0;
};

class Simulator {
 public:
  explicit Simulator(std::shared_ptr<const SimModel> model);

  const SimModel& model() const { return *model_; }

  /// Tissue at rest, needle undeformed with its base at `base`, nothing punctured.
  SimState initial_state(const Pose& base) const;

  /// End-of-step positions of the clamped tissue nodes: a rigid motion of their rest positions,
  /// or per node ((3 n_fixed) m, in TissueModel::fixed_nodes() order). Call before prepare().
  void set_clamp_pose(SimState& state, const Pose& clamp) const;
  void set_clamp_targets(SimState& state, const Eigen::VectorXd& targets) const;

  /// Which base end poses finish() may be given after prepare(): any (the default: probes,
  /// linearize(), a pose known only after the controller), or base_end alone (the needle's
  /// base-response columns G are then not computed: Simulator::step, a controller that
  /// commands before the step's mechanics).
  enum class FinishAt { kAnyPose, kBaseEndOnly };
  /// MM phase and the pose-independent part of FE: rotations, assembly, factorization (or its
  /// reuse), tissue free motion, the constraint set of `state`, H, and W. `base_end` is the
  /// nominal needle-base pose at the end of the step. Updates state.tissue.rotations only.
  void prepare(SimState& state, const Pose& base_end, FinishAt finish_at = FinishAt::kAnyPose);

  /// How finish() solves the constraint problem: kSolve, the complementarity solve (the set of
  /// rows it leaves on their bounds is remembered); kHoldSet, with the set of this prepared step's
  /// last kSolve finish held (GaussSeidelSolver::solve_with_set: smooth in the base pose, for
  /// finite differences), or solved where there is none or the held solve fails.
  enum class ConstraintSet { kSolve, kHoldSet };
  /// FE phase for the base end pose `base_end`: needle free motion, free gaps, PGS, correction,
  /// integration, puncture / shaft point bookkeeping. `state` must be the one given to prepare();
  /// `out` receives the next state (may be `state` itself only for the last finish of a step).
  StepReport finish(const SimState& state, const Pose& base_end, SimState& out,
                    ConstraintSet set = ConstraintSet::kSolve);

  /// prepare + finish in place.
  StepReport step(SimState& state, const Pose& base_end);

  /// The constraint points of the prepared step (world positions at the start of the step).
  const std::vector<ConstraintPointView>& constraint_points() const { return views_; }
  /// The last prepared constraint problem (W, free gaps, blocks) and its forces.
  const ConstraintProblem& problem() const { return problem_; }
  const Eigen::VectorXd& forces() const { return lambda_; }
  /// Warm-start forces of the prepared step (m) N: what the PGS of finish() starts from.
  const Eigen::VectorXd& warm_start() const { return lambda_warm_; }
  /// The prepared step as an affine map of the base increment and the forces (see
  /// sim/step_linearization.hpp). `state` must be the one given to prepare() (kAnyPose).
  void linearize(const SimState& state, StepLinearization& out) const;

  /// The constraint solver's active-set direct stage (sim/gauss_seidel.hpp; on by default). Off:
  /// PGS sweeps only, for comparisons (bench/table2_bench.cpp).
  void set_direct_start(bool on) { direct_start_ = on; }

 private:
  /// One constraint point of the prepared step.
  struct Point {
    ConstraintPointKind kind = ConstraintPointKind::kShaft;
    int shaft_index = -1;  // index into SimState::shaft_points (kShaft)
    TetLocation at;        // tissue material point
    int rows = 0, first_row = 0;
    Mat3 dirs = Mat3::Identity();                       // world row directions (columns 0..rows-1)
    Vec3 gap0 = Vec3::Zero();                           // p_needle - p_tissue at the start of the step (m)
    Vec3 tissue_free = Vec3::Zero();                    // free displacement of the tissue point over the step (m)
    BeamPointJacobian jac;                              // needle point Jacobian on its element's two nodes
    Eigen::Matrix<double, 3, Eigen::Dynamic> needle_j;  // J_free (3 x free DOFs)
    Eigen::Matrix<double, Eigen::Dynamic, 3> needle_c;  // A_n^-1 J_free^T (free DOFs x 3)
    int cache = -1;                                     // tissue compliance entry
  };
  void build_constraint_set(const SimState& state);
  /// The cache entry of the material point `at`, computed if missing: by one solve of P^T, or
  /// (from_nodes, once tet_nodes_ready) as the barycentric sum of its tet's node columns.
  int tissue_compliance(const TetLocation& at, bool from_nodes = false);
  /// The tissue material point now at world point y (m), located through the rest mesh.
  TetLocation locate_material(const SimState& state, const Vec3& y) const;
  /// Whether the needle passes through `body` (it holds one of the state's shaft points).
  bool has_entered(const SimState& state, int body) const;
  /// The body whose current configuration contains the tip, if it is `previous` (the tip stays
  /// in a body until it leaves it, even after retraction removed that body's shaft points) or
  /// one the needle passes through; else -1 (free space).
  int tip_body_of(const SimState& state, int previous) const;

  std::shared_ptr<const SimModel> model_;
  TissueSystem tissue_;
  BeamSystem needle_;
  GaussSeidelSolver pgs_;
  bool direct_start_ = true;

  // Prepared step.
  bool prepared_ = false;
  Pose base_end_nominal_;
  double mm_ms_ = 0.0, fe_prepare_ms_ = 0.0;
  int compliance_points_ = 0;  // columns computed by this step's prepare (StepReport)
  std::vector<Point> points_;
  std::vector<ConstraintPointView> views_;
  ConstraintProblem problem_;
  Eigen::VectorXd g_static_;  // (m) gap part independent of the base pose (m)
  Eigen::VectorXd tissue_dv_free_;
  Eigen::VectorXd lambda_, lambda_warm_;
  ActiveSet held_set_;  // the set of the last kSolve finish of this prepared step
  bool held_valid_ = false;

  // Compliance cache: A0^-1 P^T per material point, valid for one tissue factorization.
  struct CacheEntry {
    TetLocation at;
    long factorization = -1;
    Eigen::Matrix<double, Eigen::Dynamic, 3> columns;
  };
  std::vector<CacheEntry> cache_;
  // A0^-1 E^T per node (E: its 3 rows of the identity), for the tip: its material point is new
  // every step but its tet changes only when it crosses a face, so its columns are the
  // barycentric sum of its tet's nodes' columns and a step solves only for the nodes it has not
  // met since the last factorization.
  struct NodeEntry {
    int node = -1;
    long factorization = -1;
    Eigen::Matrix<double, Eigen::Dynamic, 3> columns;
  };
  std::vector<NodeEntry> node_cache_;
  const Eigen::Matrix<double, Eigen::Dynamic, 3>& node_compliance(int node);
  /// Whether every node of `tet` has its columns for the factor in use, after solving for at most
  /// one missing node (none in a step whose factor changed): a new factor's node columns are
  /// spread over the following steps, which solve the tip's point directly meanwhile, so no step
  /// costs more than it did with the tip's point solved every step.
  bool tet_nodes_ready(int tet);

  // finish() scratch.
  Eigen::VectorXd needle_dv_, tissue_dv_, full_dq_;
};

}  // namespace needlesteer::sim
