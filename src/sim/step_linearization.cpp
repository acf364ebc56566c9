// Simulator::linearize: the same algebra as Simulator::finish, kept affine (see the header).
#include "core/error.hpp"
#include "core/layers.hpp"
#include "sim/simulator.hpp"

namespace needlesteer::sim {

void Simulator::linearize(const SimState& state, StepLinearization& out) const {
  NS_CHECK(prepared_, "Simulator::linearize without prepare");
  const BeamModel& beam = model_->needle();
  const double h = model_->sim().dt;
  const int nf = beam.free_dofs(), nd = beam.dofs(), m = problem_.rows();
  const auto& G = needle_.base_response();

  out.dq0.resize(nd);
  out.dq0.head<6>() = Pose::delta(state.needle.base, base_end_nominal_);
  out.dq0.tail(nf) = h * (state.needle.v.tail(nf) + needle_.free_dv());
  out.Qd.setZero(nd, 6);
  out.Qd.topRows<6>().setIdentity();
  out.Qd.bottomRows(nf) = h * G;
  out.Ql.setZero(nd, m);
  out.g0.resize(m);
  out.B.resize(m, 6);
  for (const auto& p : points_) {
    const auto D = p.dirs.leftCols(p.rows);
    // Needle correction dv += h C F with F = D lambda, and dq = h dv.
    out.Ql.block(6, p.first_row, nf, p.rows) = (h * h) * (p.needle_c * D);
    const int a = 6 * p.jac.node_a;
    const Vec3 move0 = p.jac.J * out.dq0.segment<12>(a);
    out.g0.segment(p.first_row, p.rows) = D.transpose() * (p.gap0 + move0 - p.tissue_free);
    out.B.middleRows(p.first_row, p.rows) = D.transpose() * (p.jac.J * out.Qd.middleRows<12>(a));
  }
}

}  // namespace needlesteer::sim
