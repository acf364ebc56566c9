#include "control/obj_constraint_controller.hpp"
#include "core/layers.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "control/damped_least_squares.hpp"
#include "control/objectives.hpp"
#include "core/error.hpp"

namespace needlesteer::control {
namespace {

/// Two unit vectors normal to unit a, as the rows of a (2 x 3) matrix.
Eigen::Matrix<double, 2, 3> normal_basis(const Vec3& a) {
  const Vec3 e = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 n1 = a.cross(e).normalized(), n2 = a.cross(n1);
  Eigen::Matrix<double, 2, 3> B;
  B.row(0) = n1.transpose();
  B.row(1) = n2.transpose();
  return B;
}

/// A friction or cutting row is sliding when its warm force sits on the bound (within 1%).
bool on_bound(double force, double bound) { return bound > 0.0 && std::abs(force) >= 0.99 * bound; }

}  // namespace

ObjConstraintController::ObjConstraintController(const ObjConstraintConfig& config, const ObjectiveWeights& weights,
                                                 const ControllerSetup& setup)
    : config_(config), weights_(weights), robot_(setup.robot), dt_(setup.dt) {
  if (!(dt_ > 0.0)) throw InputError("controller", "obj-constraint: the control period must be positive");
}

void ObjConstraintController::objective_rows(const ControlContext& ctx) {
  const BeamState& nd = ctx.state->needle;
  const int n = static_cast<int>(nd.x.size()), tip = 6 * (n - 1);
  S_.setZero(10, 6 * n);
  e0_.resize(10);
  const ObjectiveReferences& ref = ctx.next;

  // e_p: the tip moves by dx_tip.
  e0_.head<3>() = weights_.position * (ref.target - nd.tip());
  S_.block<3, 3>(0, tip) = -weights_.position * Mat3::Identity();

  // theta_1: tip direction t rotated by r_tip: t + r x t = t - [t]x r.
  const Vec3 o = ref.target_tangent.normalized(), t = nd.tip_direction();
  const Eigen::Matrix<double, 2, 3> Bo = normal_basis(o);
  e0_.segment<2>(3) = weights_.theta1 * (Bo * t);
  S_.block<2, 3>(3, tip + 3) = -weights_.theta1 * (Bo * skew(t));

  // theta_2: base axis n vs e = unit(entry - base); e moves by -P_e dp / |entry - base|.
  const Vec3 nb = nd.base.R.col(0), to_entry = ref.entry_point - nd.base.p;
  const double dist = std::max(to_entry.norm(), 1e-9);
  const Vec3 e = to_entry / dist;
  const Eigen::Matrix<double, 2, 3> Be = normal_basis(e);
  e0_.segment<2>(5) = weights_.theta2 * (Be * nb);
  S_.block<2, 3>(5, 0) = (weights_.theta2 / dist) * Be;
  S_.block<2, 3>(5, 3) = -weights_.theta2 * (Be * skew(nb));

  // e_rcm: entry minus the closest shaft point c = (1 - s) x_k + s x_{k+1}; c slides along the
  // segment, so only its motion normal to the shaft counts.
  int best_k = 0;
  double best_s = 0.0, best_d2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k + 1 < n; ++k) {
    const Vec3 ab = nd.x[k + 1] - nd.x[k];
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((ref.entry_point - nd.x[k]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (ref.entry_point - (nd.x[k] + s * ab)).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_k = k;
      best_s = s;
    }
  }
  const Vec3 a = nd.x[best_k], ab = nd.x[best_k + 1] - a;
  const Vec3 ts = ab.norm() > 0.0 ? Vec3(ab.normalized()) : Vec3(nb);
  const Mat3 Pt = Mat3::Identity() - ts * ts.transpose();
  // The weight grows with the push (weighted_rcm): linearized about the current e_rcm.
  const Vec3 e_rcm = ref.entry_point - (a + best_s * ab);
  const Mat3 D = weighted_rcm_derivative(e_rcm, weights_);
  e0_.tail<3>() = weighted_rcm(e_rcm, weights_);
  S_.block<3, 3>(7, 6 * best_k) = -(1.0 - best_s) * D * Pt;
  S_.block<3, 3>(7, 6 * (best_k + 1)) = -best_s * D * Pt;
}

Vec6 ObjConstraintController::command(const ControlContext& ctx) {
  if (!ctx.sim || !ctx.state) throw NumericalError("obj-constraint: the trial program offers no prepared simulator");
  const Simulator& sim = *ctx.sim;
  sim.linearize(*ctx.state, lin_);
  const ConstraintProblem& P = sim.problem();
  const Eigen::VectorXd& warm = sim.warm_start();
  const int m = P.rows();

  // Freeze each block's law at the warm start: equality rows (active_) and fixed forces (lam0_).
  active_.clear();
  lam0_.setZero(m);
  for (const ConstraintBlock& b : P.blocks) {
    const int r = b.first_row;
    switch (b.kind) {
      case BlockKind::kBilateral:
        for (int i = 0; i < b.size; ++i) active_.push_back(r + i);
        break;
      case BlockKind::kContact:
        if (warm[r] > 0.0) active_.push_back(r);
        break;
      case BlockKind::kLateralFriction: {
        active_.push_back(r);
        active_.push_back(r + 1);
        const double bound = b.bound_constant + b.friction_coefficient * warm.segment<2>(r).norm();
        // A new point (zero warm force) is taken as sliding: the needle is moving through it.
        if (warm[r + 2] != 0.0 && !on_bound(warm[r + 2], bound)) active_.push_back(r + 2);
        else lam0_[r + 2] = warm[r + 2];
        break;
      }
      case BlockKind::kBounded:
        if (warm[r] != 0.0 && !on_bound(warm[r], b.bound_constant)) active_.push_back(r);
        else lam0_[r] = warm[r];
        break;
    }
  }

  // lambda(u) = lam0 + L u: the equality rows W_aa lambda_a = -(g0_a + W_af lambda_f + B_a u).
  L_.setZero(m, 6);
  const int na = static_cast<int>(active_.size());
  if (na > 0) {
    Eigen::MatrixXd Waa = P.W(active_, active_);
    Eigen::Matrix<double, Eigen::Dynamic, 7> rhs(na, 7);
    const Eigen::VectorXd Wlam = P.W * lam0_;  // lam0_ is zero on the active rows
    for (int i = 0; i < na; ++i) {
      const int r = active_[static_cast<size_t>(i)];
      rhs(i, 0) = -(lin_.g0[r] + Wlam[r]);
      rhs.row(i).tail<6>() = -lin_.B.row(r);
    }
    Waa.diagonal().array() += 1e-12 * Waa.diagonal().cwiseAbs().maxCoeff();
    Eigen::LDLT<Eigen::MatrixXd> ldlt(Waa);
    const Eigen::MatrixXd sol = ldlt.solve(rhs);
    if (ldlt.info() != Eigen::Success || !sol.allFinite())
      throw NumericalError("obj-constraint: the constraint-space solve failed");
    for (int i = 0; i < na; ++i) {
      const int r = active_[static_cast<size_t>(i)];
      lam0_[r] = sol(i, 0);
      L_.row(r) = sol.row(i).tail<6>();
    }
  }

  // Objective rows as functions of u.
  objective_rows(ctx);
  dq_u_ = lin_.Qd + lin_.Ql * L_;
  value_ = e0_ + S_ * (lin_.dq0 + lin_.Ql * lam0_);
  jac_ = S_ * dq_u_;
  const Vec6 step = config_.solve.gain * inverse_step(jac_, value_, config_.solve, robot_, dt_, ctx.eef.R.col(0));
  return limit_increment(step, robot_, dt_);
}

}  // namespace needlesteer::control
