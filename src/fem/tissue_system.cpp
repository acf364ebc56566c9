#include "fem/tissue_system.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "core/error.hpp"
#include "fem/tissue_forces.hpp"

namespace needlesteer::fem {
namespace {

// The background factorization yields to the steps where they share a core: at the default
// priority it slowed the 14.4k-tet steps it overlapped 2.9 times, at nice 3 (a third of the core)
// it still ends within refactor_lag (docs/results/2026-12-25-background-refactorization.md).
// Linux sets nice per thread; elsewhere the thread keeps the default priority.
void lower_this_thread_priority() {
#ifdef __linux__
  constexpr int kNice = 3;
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kNice);
#endif
}

}  // namespace

TissueSystem::TissueSystem(std::shared_ptr<const TissueModel> model, const TissueSolverOptions& options, double dt)
    : model_(std::move(model)),
      options_(options),
      h_(dt),
      solver_(sparse_backend_from_name(options.backend, model_->num_free_dofs())) {
  if (!(dt > 0)) throw InputError("dt", "time step must be positive");
  if (options.refactor_every < 1) throw InputError("refactor_every", "must be >= 1");
  if (!(options.refactor_rotation_threshold > 0)) throw InputError("refactor_rotation_threshold", "must be positive");
  if (!(options.pcg_tolerance > 0)) throw InputError("pcg_tolerance", "must be positive");
  if (options.pcg_max_iterations < 1) throw InputError("pcg_max_iterations", "must be >= 1");
  if (options.refactor_lag < 0) throw InputError("refactor_lag", "must be >= 0");
  factorized_free_motion_ = options.free_motion == FreeMotionSolve::kFactorized;
  const int nf = model_->num_free_dofs(), n = model_->num_dofs();
  for (int b = 0; b < model_->num_bodies(); ++b) {
    const TissueMaterial& mat = model_->material(b);
    scales_.push_back({1.0 + h_ * mat.rayleigh_mass, h_ * (h_ + mat.rayleigh_stiffness)});
  }
  A_ = model_->free_pattern().make_matrix();
  if (nf > 0) solver_.analyze(A_);
  if (nf > 0 && options.refactor_lag > 0) {  // the symbolic analysis here, not in a step's time
    background_ = std::make_unique<Background>(solver_.backend());
    background_->A = A_;  // the pattern, assembled on the thread
    background_->solver.analyze(A_);
  }
  b_.setZero(nf);
  dv_free_.setZero(nf);
  r_.setZero(nf);
  z_.setZero(nf);
  p_.setZero(nf);
  q_.setZero(nf);
  dv_.setZero(n);
  f_.setZero(n);
  w_.setZero(n);
  kw_.setZero(n);
}

TissueSystem::~TissueSystem() = default;
TissueSystem::TissueSystem(TissueSystem&&) noexcept = default;

bool TissueSystem::refactor_due(const TissueState& state) {
  stats_.max_rotation_change = 0;
  if (!solver_.factorized() || steps_since_factorization_ + 1 >= options_.refactor_every) return true;
  // Smallest trace of R_now R_fact^T = largest relative rotation angle (trace = 1 + 2 cos angle).
  double min_trace = 3.0;
  for (int e = 0; e < model_->num_tets(); ++e)
    min_trace = std::min(min_trace, (state.rotations[e].cwiseProduct(factor_rotations_[e])).sum());
  stats_.max_rotation_change = std::acos(std::clamp((min_trace - 1.0) / 2.0, -1.0, 1.0));
  return stats_.max_rotation_change > options_.refactor_rotation_threshold;
}

void TissueSystem::assemble(TissueState& state, const Vec3& gravity, const Eigen::VectorXd* f_ext) {
  const TissueModel& m = *model_;
  NS_CHECK(state.x.size() == m.num_dofs() && state.v.size() == m.num_dofs(), "TissueSystem: state size mismatch");
  if (f_ext) NS_CHECK(f_ext->size() == m.num_dofs(), "TissueSystem: f_ext size != 3n");
  update_rotations(m, state.x, state.rotations);

  // Total force f = elastic + M g + f_ext.
  internal_force(m, state.x, state.rotations, f_);
  for (int i = 0; i < m.num_nodes(); ++i) f_.segment<3>(3 * i) += m.lumped_mass()[i] * gravity;
  if (f_ext) f_ += *f_ext;

  // w = v + dv_c: the fixed nodes' end-of-step velocity (target - x)/h, the free nodes' v.
  w_ = state.v;
  dv_.setZero();
  const auto& fixed = m.fixed_nodes();
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const int i = fixed[k];
    const Vec3 v_end = (state.fixed_target.segment<3>(3 * k) - state.x.segment<3>(3 * i)) / h_;
    w_.segment<3>(3 * i) = v_end;
    dv_.segment<3>(3 * i) = v_end - state.v.segment<3>(3 * i);
  }
  stiffness_multiply(m, state.rotations, w_, kw_);
  // Each body's own Rayleigh damping: alpha_b, beta_b of the node's (element's) body.
  for (int k = 0; k < m.num_free_nodes(); ++k) {
    const int i = m.free_nodes()[k];
    const TissueMaterial& mat = m.material(m.body_of_node(i));
    const double alpha = mat.rayleigh_mass, beta = mat.rayleigh_stiffness;
    b_.segment<3>(3 * k) = h_ * (f_.segment<3>(3 * i) - alpha * m.lumped_mass()[i] * state.v.segment<3>(3 * i) -
                                 (h_ + beta) * kw_.segment<3>(3 * i));
  }
  if (!b_.allFinite()) throw NumericalError("tissue: non-finite right-hand side");

  stats_ = {};
  factor_is_current_ = false;
  if (m.num_free_dofs() == 0) return;
  // A background factor is switched in at its fixed step, before anything uses the factor.
  if (background_ && background_->done.valid() && --background_->steps_left == 0) switch_in_background();
  const bool in_flight = background_ && background_->done.valid();
  const bool due = refactor_due(state) && !in_flight;  // (measures the rotation change either way)
  const bool in_step = due && (options_.refactor_lag == 0 || !solver_.factorized());
  // The PCG needs the current A every step; the factorized free motion only to refactorize (in
  // the step; a background refactorization assembles its own).
  if (in_step || !factorized_free_motion_) assemble_free_system(m, state.rotations, scales_, A_);
  if (in_step) refactorize_now(state);
  else if (due) start_background(state);
  ++steps_since_factorization_;
}

void TissueSystem::refactorize_now(const TissueState& state) {
  solver_.factorize(A_);
  factor_rotations_ = state.rotations;
  ++factorization_count_;
  steps_since_factorization_ = -1;  // this step's A: counted from the next step
  factor_is_current_ = true;
  stats_.refactorized = true;
  stats_.max_rotation_change = 0;  // measured against the factorization now in use
}

void TissueSystem::start_background(const TissueState& state) {
  // The step copies the rotations only: assembly and factorization are the thread's (the model
  // outlives it: background_ is destroyed, waited for, first).
  Background& bg = *background_;
  bg.rotations = state.rotations;
  bg.steps_left = options_.refactor_lag;
  bg.done = std::async(std::launch::async, [&bg, model = model_.get(), scales = scales_] {
    lower_this_thread_priority();
    assemble_free_system(*model, bg.rotations, scales, bg.A);
    bg.solver.factorize(bg.A);
  });
  steps_since_factorization_ = -1;  // the refactor_every count runs from the step being factorized
  stats_.refactor_started = true;
}

void TissueSystem::switch_in_background() {
  Background& bg = *background_;
  bg.done.get();  // waits; a failed factorization throws here, at this fixed step
  std::swap(solver_, bg.solver);
  factor_rotations_.swap(bg.rotations);
  if (factorized_free_motion_) A_.swap(bg.A);  // system_matrix(): the matrix of the factor in use
  ++factorization_count_;
  stats_.refactorized = true;
}

void TissueSystem::pcg(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  // Conjugate gradients on the current A, preconditioned by the stale factorization A0^-1,
  // started from x as it comes: the last step's free motion, since dv changes little from step
  // to step (docs/results/2026-12-25-stress-form-step.md). It takes at least one iteration from
  // there: accepting a start that already met the tolerance let the settling gel's energy creep
  // (Simulator.TenThousandStepsWithoutEnergyBlowUp).
  const double bnorm = b.norm();
  stats_.pcg_iterations = 0;
  stats_.pcg_relative_residual = 0;
  if (bnorm == 0) {
    x.setZero();
    return;
  }
  r_ = b;
  r_.noalias() -= A_ * x;
  solver_.solve(r_, z_);
  p_ = z_;
  double rz = r_.dot(z_);
  for (int it = 1; it <= options_.pcg_max_iterations; ++it) {
    q_.noalias() = A_ * p_;
    const double pq = p_.dot(q_);
    if (!(pq > 0)) throw NumericalError("tissue PCG: system matrix not positive definite");
    const double step = rz / pq;
    x += step * p_;
    r_ -= step * q_;
    stats_.pcg_iterations = it;
    stats_.pcg_relative_residual = r_.norm() / bnorm;
    if (stats_.pcg_relative_residual <= options_.pcg_tolerance) return;
    solver_.solve(r_, z_);
    const double rz_new = r_.dot(z_);
    p_ = z_ + (rz_new / rz) * p_;
    rz = rz_new;
  }
  throw NumericalError("tissue PCG did not converge in " + std::to_string(options_.pcg_max_iterations) +
                       " iterations (relative residual " + std::to_string(stats_.pcg_relative_residual) + ")");
}

const Eigen::VectorXd& TissueSystem::solve_free_motion() {
  if (model_->num_free_dofs() == 0) return dv_;
  if (factor_is_current_ || factorized_free_motion_) {
    solver_.solve(b_, dv_free_);  // A0 = A: exact; factorized: A0^-1 b by design
    stats_.pcg_iterations = 0;
    stats_.pcg_relative_residual = 0;
  } else {
    pcg(b_, dv_free_);
  }
  if (!dv_free_.allFinite()) throw NumericalError("tissue: non-finite free motion");
  model_->scatter_free(dv_free_, dv_);
  return dv_;
}

void TissueSystem::apply_inverse(const Eigen::Ref<const Eigen::MatrixXd>& rhs, Eigen::Ref<Eigen::MatrixXd> out) const {
  const TissueModel& m = *model_;
  NS_CHECK(rhs.rows() == m.num_dofs() && out.rows() == m.num_dofs() && out.cols() == rhs.cols(),
           "TissueSystem::apply_inverse: shape mismatch");
  out.setZero();
  if (m.num_free_dofs() == 0 || rhs.cols() == 0) return;
  NS_CHECK(solver_.factorized(), "TissueSystem::apply_inverse before assemble");
  const Eigen::Index k = rhs.cols();
  if (rhs_free_.cols() != k) {
    rhs_free_.resize(m.num_free_dofs(), k);
    out_free_.resize(m.num_free_dofs(), k);
  }
  for (int j = 0; j < m.num_free_nodes(); ++j)
    rhs_free_.middleRows<3>(3 * j) = rhs.middleRows<3>(3 * m.free_nodes()[j]);
  solver_.solve_many(rhs_free_, out_free_);
  for (int j = 0; j < m.num_free_nodes(); ++j)
    out.middleRows<3>(3 * m.free_nodes()[j]) = out_free_.middleRows<3>(3 * j);
}

Eigen::Matrix<double, Eigen::Dynamic, 3> TissueSystem::point_compliance(const TetLocation& at) const {
  const TissueModel& m = *model_;
  NS_CHECK(at.tet >= 0 && at.tet < m.num_tets(), "point_compliance: bad tet index");
  Eigen::MatrixXd Pt = Eigen::MatrixXd::Zero(m.num_dofs(), 3);
  for (int a = 0; a < 4; ++a) Pt.middleRows<3>(3 * m.mesh().tets[at.tet][a]) += at.bary[a] * Mat3::Identity();
  Eigen::MatrixXd out(m.num_dofs(), 3);
  apply_inverse(Pt, out);
  return out;
}

void TissueSystem::integrate(TissueState& state, const Eigen::VectorXd& dv) const {
  const TissueModel& m = *model_;
  NS_CHECK(dv.size() == m.num_dofs(), "TissueSystem::integrate: dv size != 3n");
  state.v += dv;
  const auto& fixed = m.fixed_nodes();
  for (std::size_t k = 0; k < fixed.size(); ++k) {  // exactly on the prescribed path
    const int i = fixed[k];
    state.v.segment<3>(3 * i) = (state.fixed_target.segment<3>(3 * k) - state.x.segment<3>(3 * i)) / h_;
  }
  state.x += h_ * state.v;
  for (std::size_t k = 0; k < fixed.size(); ++k)
    state.x.segment<3>(3 * fixed[k]) = state.fixed_target.segment<3>(3 * k);
  if (!state.x.allFinite()) throw NumericalError("tissue: non-finite positions after the step");
}

}  // namespace needlesteer::fem
