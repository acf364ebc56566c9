#include "fem/beam_system.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"

namespace needlesteer::fem {

BeamSystem::BeamSystem(const BeamModel& model) : model_(&model) {
  const int n = model.dofs(), nf = model.free_dofs();
  m_.setZero(n, n);
  k_.setZero(n, n);
  a_.setZero(n, n);
  a_ff_.setZero(nf, nf);
  f_.setZero(n);
  b_.setZero(n);
  scratch_.setZero(n);
  rhs_.setZero(nf);
  free_dv_.setZero(nf);
  g_.setZero(nf, 6);
  factor_.compute(Eigen::MatrixXd::Identity(nf, nf));  // sizes its blocks
}

void BeamSystem::assemble(const BeamState& state, double h, const Pose& base_end, bool base_response) {
  NS_CHECK(h > 0, "time step must be positive");
  const BeamModel& model = *model_;
  const int nf = model.free_dofs();
  const double alpha = model.rayleigh_mass(), beta = model.rayleigh_stiffness();
  h_ = h;
  base_end_ = base_end;
  beam_mass(model, state, m_);
  beam_stiffness(model, state, BeamTangent::kMaterial, k_);
  beam_internal_force(model, state, f_);

  a_ = (1.0 + h * alpha) * m_ + (h * (h + beta)) * k_;
  b_ = f_;
  scratch_.noalias() = m_ * state.v;
  b_ -= alpha * scratch_;
  scratch_.noalias() = k_ * state.v;
  b_ -= (h + beta) * scratch_;
  b_ *= h;

  base_dv_ = Pose::delta(state.base, base_end) / h - state.v.head<6>();
  a_ff_ = a_.bottomRightCorner(nf, nf);
  rhs_ = b_.tail(nf);
  rhs_.noalias() -= a_.bottomLeftCorner(nf, 6) * base_dv_;
  if (!rhs_.allFinite() || !a_ff_.allFinite()) throw NumericalError("needle step: non-finite matrix or force");

  if (!factor_.compute(a_ff_)) throw NumericalError("needle step: system matrix is not positive definite");
  free_dv_ = rhs_;
  factor_.solve_in_place(free_dv_);
  has_g_ = base_response;
  if (!base_response) return;
  g_ = a_.bottomLeftCorner(nf, 6);
  factor_.solve_in_place(Eigen::Ref<Eigen::MatrixXd>(g_));
  g_ *= -1.0 / h;
}

const Eigen::Matrix<double, Eigen::Dynamic, 6>& BeamSystem::base_response() const {
  NS_CHECK(has_g_, "BeamSystem::base_response after an assemble() without it");
  return g_;
}

void BeamSystem::solve_in_place(Eigen::Ref<Eigen::VectorXd> x) const { factor_.solve_in_place(x); }
void BeamSystem::solve_in_place(Eigen::Ref<Eigen::MatrixXd> X) const { factor_.solve_in_place(X); }

void BeamSystem::apply(BeamState& state, const Eigen::Ref<const Eigen::VectorXd>& dv_free) const {
  NS_CHECK(dv_free.size() == model_->free_dofs(), "velocity increment has the wrong size");
  advance_beam(*model_, h_, state, dv_free, base_end_);
}

void advance_beam(const BeamModel& model, double h, BeamState& state, const Eigen::Ref<const Eigen::VectorXd>& dv_free,
                  const Pose& base_end) {
  if (!dv_free.allFinite()) throw NumericalError("needle step: non-finite velocity increment");
  state.v.head<6>() = Pose::delta(state.base, base_end) / h;
  state.v.tail(model.free_dofs()) += dv_free;
  for (int i = 1; i < model.nodes(); ++i) {
    state.x[i] += h * state.v.segment<3>(6 * i);
    state.R[i] = so3_exp(h * state.v.segment<3>(6 * i + 3)) * state.R[i];
  }
  state.base = base_end;
  state.x[0] = base_end.p;
  state.R[0] = base_end.R;
  update_frames(model, state);
}

}  // namespace needlesteer::fem
