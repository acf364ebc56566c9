#include "sim/simulator.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "fem/beam_interpolation.hpp"

namespace needlesteer::sim {
namespace {

// m: how far the first entry point must be ahead of the tip for the needle to be out (round-off
// must not pull out a needle resting right at the entry).
constexpr double kPulledOut = 1e-6;

// Free tissue nodes from which `free_motion: auto` takes the factorized free motion: there a
// triangular solve costs more than the rest of the step (docs/results/2026-12-18-mesh-size.md).
constexpr int kFactorizedFromFreeNodes = 2000;

TissueSolverOptions solver_options(const SimConfig& c, int free_nodes) {
  const bool factorized = c.free_motion == FreeMotion::kAuto ? free_nodes >= kFactorizedFromFreeNodes
                                                             : c.free_motion == FreeMotion::kFactorized;
  // From the same size a factorization costs several steps (docs/results/2026-12-18-mesh-size.md).
  const bool background = c.background_refactor == BackgroundRefactor::kAuto
                              ? free_nodes >= kFactorizedFromFreeNodes && c.refactor_every > 1
                              : c.background_refactor == BackgroundRefactor::kOn;
  return {.backend = c.linear_solver,
          .refactor_every = c.refactor_every,
          .refactor_rotation_threshold = c.refactor_rotation_threshold,
          .pcg_tolerance = c.pcg_tolerance,
          .pcg_max_iterations = c.pcg_max_iterations,
          .free_motion = factorized ? FreeMotionSolve::kFactorized : FreeMotionSolve::kPcg,
          .refactor_lag = background ? c.refactor_lag : 0};
}

/// Two unit vectors completing t (unit) to a right-handed orthonormal frame (t, n1, n2).
void lateral_frame(const Vec3& t, Vec3& n1, Vec3& n2) {
  const Vec3 e = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  n1 = t.cross(e).normalized();
  n2 = t.cross(n1);
}

/// 3x3 block P_i C of a (3n x 3) compliance C for the material point `at` (barycentric rows).
Mat3 interpolate_rows(const std::vector<Tet>& tets, const TetLocation& at,
                      const Eigen::Matrix<double, Eigen::Dynamic, 3>& C) {
  Mat3 out = Mat3::Zero();
  const Tet& tet = tets[at.tet];
  for (int k = 0; k < 4; ++k) out += at.bary[k] * C.middleRows<3>(3 * tet[k]);
  return out;
}

/// The entry triangle of one body under the tip: the triangle with the largest smallest
/// barycentric weight of the tip's projection (so a tip on a shared edge is found whichever way
/// the surface deformed), within `margin` of its plane.
struct EntryContact {
  bool found = false;
  double distance = 0.0;           // m: signed distance of the tip from the triangle's plane (> 0 outside)
  Vec3 rest_point = Vec3::Zero();  // m: the tip's projection, rest frame
};

EntryContact entry_contact(const SimModel& M, int body, const Eigen::VectorXd& x, const Vec3& tip, double margin) {
  EntryContact best;
  double best_inside = -0.01;  // allowed barycentric overshoot
  const Eigen::VectorXd& X0 = M.tissue().rest_positions();
  for (const Tri& tri : M.entry_triangles(body)) {
    const Vec3 a = x.segment<3>(3 * tri[0]), b = x.segment<3>(3 * tri[1]), c = x.segment<3>(3 * tri[2]);
    const Vec3 n = (b - a).cross(c - a).normalized();
    const double dist = n.dot(tip - a);
    if (!(std::abs(dist) < margin)) continue;
    const Vec3 q = tip - dist * n;
    const Vec3 e0 = b - a, e1 = c - a, e2 = q - a;
    const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = e2.dot(e0), d21 = e2.dot(e1);
    const double den = d00 * d11 - d01 * d01;
    Eigen::Vector3d w;
    w[1] = (d11 * d20 - d01 * d21) / den;
    w[2] = (d00 * d21 - d01 * d20) / den;
    w[0] = 1 - w[1] - w[2];
    if (!(w.minCoeff() > best_inside)) continue;
    best_inside = w.minCoeff();
    best.found = true;
    best.distance = dist;
    w = w.cwiseMax(0.0);
    w /= w.sum();
    best.rest_point =
        w[0] * X0.segment<3>(3 * tri[0]) + w[1] * X0.segment<3>(3 * tri[1]) + w[2] * X0.segment<3>(3 * tri[2]);
  }
  return best;
}

}  // namespace

Simulator::Simulator(std::shared_ptr<const SimModel> model)
    : model_(std::move(model)),
      tissue_(model_->tissue_ptr(), solver_options(model_->sim(), model_->tissue().num_free_nodes()), model_->sim().dt),
      needle_(model_->needle()) {}

SimState Simulator::initial_state(const Pose& base) const {
  SimState s;
  s.tissue = TissueState::at_rest(model_->tissue());
  s.needle = make_rest_state(model_->needle(), base);
  return s;
}

void Simulator::set_clamp_pose(SimState& state, const Pose& clamp) const {
  state.tissue.set_fixed_motion(model_->tissue(), clamp);
}

void Simulator::set_clamp_targets(SimState& state, const Eigen::VectorXd& targets) const {
  state.tissue.set_fixed_targets(targets);
}

TetLocation Simulator::locate_material(const SimState& state, const Vec3& y) const {
  const auto& tets = model_->tissue().mesh().tets;
  const Eigen::VectorXd& X0 = model_->tissue().rest_positions();
  const Eigen::VectorXd& x = state.tissue.x;
  // Rest position estimate: y minus the displacement of a nearby material point, corrected by
  // the residual of the current map (the displacement field is smooth at this scale).
  Vec3 rest = y;
  if (!state.shaft_points.empty()) {
    const TetLocation& near = state.shaft_points.back().at;
    rest -= near.point(tets, x) - near.point(tets, X0);
  }
  TetLocation at = model_->rest_locator().locate_nearest(rest);
  for (int it = 0; it < 3; ++it) {
    const Vec3 miss = y - at.point(tets, x);
    if (miss.norm() < 1e-12) break;
    rest += miss;
    at = model_->rest_locator().locate_nearest(rest);
  }
  // Exact weights of y in the current tet when it contains y.
  const Tet& t = tets[at.tet];
  const Eigen::Vector4d b =
      barycentric(y, x.segment<3>(3 * t[0]), x.segment<3>(3 * t[1]), x.segment<3>(3 * t[2]), x.segment<3>(3 * t[3]));
  if (b.allFinite() && b.minCoeff() >= -1e-9) at.bary = b;
  return at;
}

bool Simulator::has_entered(const SimState& state, int body) const {
  for (const ShaftPoint& p : state.shaft_points)
    if (model_->tissue().body_of_tet(p.at.tet) == body) return true;
  return false;
}

int Simulator::tip_body_of(const SimState& state, int previous) const {
  // Inside: the tip is its own material point up to this tolerance, far below one step's advance
  // (tens of micrometres) and far above the round-off of the location (1e-12 m).
  constexpr double kInside = 1e-6;  // m
  const Vec3 tip = state.needle.tip();
  const TetLocation at = locate_material(state, tip);
  if (!((tip - at.point(model_->tissue().mesh().tets, state.tissue.x)).norm() <= kInside)) return -1;
  const int body = model_->tissue().body_of_tet(at.tet);
  return body == previous || has_entered(state, body) ? body : -1;
}

namespace {
/// The entry of `node` for factorization `fc` in a node cache, or nullptr.
template <class Entries>
auto* cached_node(Entries& cache, int node, long fc) {
  const auto it =
      std::find_if(cache.begin(), cache.end(), [&](const auto& e) { return e.node == node && e.factorization == fc; });
  return it == cache.end() ? nullptr : &*it;
}
}  // namespace

const Eigen::Matrix<double, Eigen::Dynamic, 3>& Simulator::node_compliance(int node) {
  const long fc = tissue_.factorization_count();
  if (const auto* known = cached_node(node_cache_, node, fc)) return known->columns;
  // Reuse a stale entry's storage when there is one.
  auto stale =
      std::find_if(node_cache_.begin(), node_cache_.end(), [&](const NodeEntry& e) { return e.factorization != fc; });
  NodeEntry& e = stale != node_cache_.end() ? *stale : node_cache_.emplace_back();
  e.node = node;
  e.factorization = fc;
  const fem::TissueModel& tissue = model_->tissue();
  e.columns.setZero(tissue.num_dofs(), 3);
  if (!tissue.is_fixed(node)) {  // a fixed node's columns are zero (apply_inverse's fixed rows)
    Eigen::Matrix<double, Eigen::Dynamic, 3> unit =
        Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(tissue.num_dofs(), 3);
    unit.middleRows<3>(3 * node).setIdentity();
    tissue_.apply_inverse(unit, e.columns);
    ++compliance_points_;
  }
  return e.columns;
}

bool Simulator::tet_nodes_ready(int tet) {
  const fem::TissueModel& tissue = model_->tissue();
  const long fc = tissue_.factorization_count();
  // A step whose factor changed recomputes every point already: it solves no node.
  bool solved_one = tissue_.stats().refactorized;
  for (const int node : tissue.mesh().tets[tet]) {
    if (tissue.is_fixed(node) || cached_node(node_cache_, node, fc)) continue;
    if (solved_one) return false;
    node_compliance(node);
    solved_one = true;
  }
  return true;
}

int Simulator::tissue_compliance(const TetLocation& at, bool from_nodes) {
  const long fc = tissue_.factorization_count();
  for (std::size_t i = 0; i < cache_.size(); ++i) {
    auto& e = cache_[i];
    if (e.factorization == fc && e.at.tet == at.tet && e.at.bary == at.bary) return static_cast<int>(i);
  }
  // Reuse a stale entry's storage when there is one.
  std::size_t slot = cache_.size();
  for (std::size_t i = 0; i < cache_.size(); ++i)
    if (cache_[i].factorization != fc) {
      slot = i;
      break;
    }
  if (slot == cache_.size()) cache_.emplace_back();
  cache_[slot].at = at;
  cache_[slot].factorization = fc;
  auto& columns = cache_[slot].columns;
  if (from_nodes && tet_nodes_ready(at.tet)) {
    const Tet& tet = model_->tissue().mesh().tets[at.tet];
    columns.setZero(model_->tissue().num_dofs(), 3);
    for (int k = 0; k < 4; ++k)  // a fixed node's columns are zero
      if (!model_->tissue().is_fixed(tet[k])) columns.noalias() += at.bary[k] * node_compliance(tet[k]);
  } else {
    columns = tissue_.point_compliance(at);
    ++compliance_points_;
  }
  return static_cast<int>(slot);
}

void Simulator::build_constraint_set(const SimState& state) {
  const SimModel& M = *model_;
  const BeamModel& beam = M.needle();
  const auto& tets = M.tissue().mesh().tets;
  const Eigen::VectorXd& x = state.tissue.x;
  const InsertionConfig& ins = M.insertion();
  const double h = M.sim().dt, L = beam.length();
  points_.clear();
  views_.clear();

  auto add_point = [&](ConstraintPointKind kind, int shaft_index, const TetLocation& at, double s, int rows,
                       const Mat3& dirs) {
    Point p;
    p.kind = kind;
    p.shaft_index = shaft_index;
    p.at = at;
    p.rows = rows;
    p.dirs = dirs;
    const Vec3 pt = at.point(tets, x);
    const BeamPoint bp = beam_point(beam, state.needle, s);
    p.gap0 = bp.position - pt;
    p.tissue_free = Vec3::Zero();
    const Tet& tet = tets[at.tet];
    for (int k = 0; k < 4; ++k)
      p.tissue_free +=
          at.bary[k] * h * (state.tissue.v.segment<3>(3 * tet[k]) + tissue_dv_free_.segment<3>(3 * tet[k]));
    p.jac = beam_point_jacobian(beam, state.needle, s);
    p.needle_j = beam_point_jacobian_free(beam, state.needle, s);
    p.needle_c = p.needle_j.transpose();
    needle_.solve_in_place(Eigen::Ref<Eigen::MatrixXd>(p.needle_c));
    points_.push_back(std::move(p));
    views_.push_back({kind, pt, bp.position, rows});
  };

  // Contact: while the tip is in free space (before the first puncture, or between two bodies),
  // unilateral contact with the entry surface of a body the needle has not entered yet.
  if (state.tip_body < 0) {
    EntryContact best;
    for (int b = 0; b < M.tissue().num_bodies(); ++b) {
      if (has_entered(state, b)) continue;
      const EntryContact c = entry_contact(M, b, x, state.needle.tip(), 0.25 * ins.constraint_spacing);
      // The surface nearest to the tip is the one it touches (a thin skin's and the tissue's
      // entry faces may both lie within the band).
      if (c.found && (!best.found || std::abs(c.distance) < std::abs(best.distance))) best = c;
    }
    if (best.found) {
      // The contact acts along the needle axis (the sharp tip indents the surface where it
      // touches rather than sliding over it), pushing the tip back out; g = 0 at first touch.
      Mat3 dirs = Mat3::Zero();
      dirs.col(0) = -state.needle.tip_direction();
      add_point(ConstraintPointKind::kContact, -1, M.rest_locator().locate_nearest(best.rest_point), L, 1, dirs);
    }
  }
  const bool viscous = ins.friction == ShaftFriction::kViscous && ins.viscous_friction > 0;
  const int shaft_rows = (ins.friction == ShaftFriction::kCoulomb || viscous) ? 3 : 2;
  double s_newest = 0.0;
  for (std::size_t i = 0; i < state.shaft_points.size(); ++i) {
    const TetLocation& at = state.shaft_points[i].at;
    const double s = project_onto_beam(beam, state.needle, at.point(tets, x));
    Mat3 dirs;
    const Vec3 t = beam_point(beam, state.needle, s).tangent;
    Vec3 n1, n2;
    lateral_frame(t, n1, n2);
    dirs << n1, n2, t;
    add_point(ConstraintPointKind::kShaft, static_cast<int>(i), at, s, shaft_rows, dirs);
    s_newest = s;
  }
  if (state.tip_body >= 0) {
    // The tip: lateral rows keep it cutting along its axis; the axial row carries the cutting
    // force. Right after a shaft point was created at the tip, its lateral rows would duplicate
    // that point's, so only the axial row is kept until the tip has moved a quarter spacing on.
    const Vec3 t = state.needle.tip_direction();
    Vec3 n1, n2;
    lateral_frame(t, n1, n2);
    const bool lateral = state.shaft_points.empty() || L - s_newest > 0.25 * ins.constraint_spacing;
    Mat3 dirs;
    if (lateral) dirs << n1, n2, t;
    else dirs << t, n1, n2;
    add_point(ConstraintPointKind::kTip, -1, locate_material(state, state.needle.tip()), L, lateral ? 3 : 1, dirs);
  }

  // Rows, blocks, warm start.
  int m = 0;
  for (auto& p : points_) {
    p.first_row = m;
    m += p.rows;
  }
  problem_.resize(m);
  lambda_warm_.setZero(m);
  for (auto& p : points_) {
    ConstraintBlock blk;
    blk.first_row = p.first_row;
    blk.size = p.rows;
    switch (p.kind) {
      case ConstraintPointKind::kContact:
        blk.kind = BlockKind::kContact;
        lambda_warm_[p.first_row] = state.contact_force;
        break;
      case ConstraintPointKind::kTip:
        blk.kind = p.rows == 3 ? BlockKind::kLateralFriction : BlockKind::kBounded;
        blk.bound_constant = ins.cutting_force;
        if (p.rows == 3) lambda_warm_.segment<3>(p.first_row) = state.tip_force;
        else lambda_warm_[p.first_row] = state.tip_force[2];
        break;
      case ConstraintPointKind::kShaft:
        blk.kind = ins.friction == ShaftFriction::kCoulomb ? BlockKind::kLateralFriction : BlockKind::kBilateral;
        blk.friction_coefficient = ins.friction_coefficient;
        blk.bound_constant = ins.shaft_grip * state.shaft_points[p.shaft_index].spacing;
        lambda_warm_.segment(p.first_row, p.rows) = state.shaft_points[p.shaft_index].force.head(p.rows);
        break;
    }
    problem_.blocks.push_back(blk);
  }

  // W = h^2 sum_bodies D_i^T H_i A^-1 H_j^T D_j, from 3 tissue and 3 needle columns per point.
  for (auto& p : points_) p.cache = tissue_compliance(p.at, p.kind == ConstraintPointKind::kTip);
  const double h2 = h * h;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Point& pi = points_[i];
    for (std::size_t j = i; j < points_.size(); ++j) {
      const Point& pj = points_[j];
      const Mat3 Wn = pi.needle_j * pj.needle_c;
      const Mat3 Wt = interpolate_rows(tets, pi.at, cache_[pj.cache].columns);
      const Eigen::MatrixXd block = h2 * pi.dirs.leftCols(pi.rows).transpose() * (Wn + Wt) * pj.dirs.leftCols(pj.rows);
      problem_.W.block(pi.first_row, pj.first_row, pi.rows, pj.rows) = block;
      if (j != i) problem_.W.block(pj.first_row, pi.first_row, pj.rows, pi.rows) = block.transpose();
    }
  }
  // Symmetrize the diagonal blocks exactly (round-off of the two bodies' products).
  for (const auto& p : points_) {
    auto D = problem_.W.block(p.first_row, p.first_row, p.rows, p.rows);
    D = (0.5 * (D + D.transpose())).eval();
  }
  // A lateral spring at each shaft point: lambda = -k g on rows 0-1, so they solve (W + 1/k) lambda
  // = -g_free. It gives the forces of neighbouring points a cost (a rigid, near-redundant set can
  // carry large self-balanced forces, whose Coulomb bounds lock the shaft).
  if (ins.shaft_lateral_stiffness > 0)
    for (const auto& p : points_)
      if (p.kind == ConstraintPointKind::kShaft)
        for (int r = 0; r < 2; ++r) problem_.W(p.first_row + r, p.first_row + r) += 1.0 / ins.shaft_lateral_stiffness;
  if (ins.friction == ShaftFriction::kViscous && ins.viscous_friction > 0)
    for (const auto& p : points_)
      if (p.kind == ConstraintPointKind::kShaft)  // lambda = -(eta L / h) g: compliance h / (eta L)
        problem_.W(p.first_row + 2, p.first_row + 2) +=
            h / (ins.viscous_friction * state.shaft_points[p.shaft_index].spacing);
}

void Simulator::prepare(SimState& state, const Pose& base_end, FinishAt finish_at) {
  const SimModel& M = *model_;
  Stopwatch sw;
  tissue_.assemble(state.tissue, M.sim().gravity);
  needle_.assemble(state.needle, M.sim().dt, base_end, finish_at == FinishAt::kAnyPose);
  mm_ms_ = sw.elapsed_ms();
  sw.restart();
  compliance_points_ = 0;
  tissue_dv_free_ = tissue_.solve_free_motion();
  base_end_nominal_ = base_end;
  build_constraint_set(state);
  fe_prepare_ms_ = sw.elapsed_ms();
  prepared_ = true;
  held_valid_ = false;
}

StepReport Simulator::finish(const SimState& state, const Pose& base_end, SimState& out, ConstraintSet set) {
  NS_CHECK(prepared_, "Simulator::finish without prepare");
  const SimModel& M = *model_;
  const BeamModel& beam = M.needle();
  const InsertionConfig& ins = M.insertion();
  const double h = M.sim().dt, L = beam.length();
  const int nf = beam.free_dofs();
  Stopwatch sw;
  StepReport rep;

  // Needle free motion for this base pose: exact through the base-response columns G.
  needle_dv_ = needle_.free_dv();
  const Vec6 d = Pose::delta(state.needle.base, base_end) - Pose::delta(state.needle.base, base_end_nominal_);
  if (!d.isZero(0.0)) {
    NS_CHECK(needle_.has_base_response(), "Simulator::finish at another base pose than prepare(..., kBaseEndOnly)'s");
    needle_dv_.noalias() += needle_.base_response() * d;
  }
  full_dq_.resize(beam.dofs());
  full_dq_.head<6>() = Pose::delta(state.needle.base, base_end);
  full_dq_.tail(nf) = h * (state.needle.v.tail(nf) + needle_dv_);

  // Free gaps.
  for (const auto& p : points_) {
    const Vec3 needle_move = p.jac.J * full_dq_.segment<12>(6 * p.jac.node_a);
    const Vec3 gap = p.gap0 + needle_move - p.tissue_free;
    problem_.g_free.segment(p.first_row, p.rows) = p.dirs.leftCols(p.rows).transpose() * gap;
  }
  lambda_ = lambda_warm_;
  GaussSeidelSettings gs;
  gs.max_iterations = M.sim().gs_max_iterations;
  gs.tolerance = M.sim().gs_tolerance;
  gs.direct_start = direct_start_;
  GaussSeidelReport pgs;
  rep.set_held = set == ConstraintSet::kHoldSet && held_valid_ && pgs_.solve_with_set(problem_, lambda_, held_set_);
  if (rep.set_held) {
    pgs.converged = true;
  } else {
    pgs = pgs_.solve(problem_, lambda_, gs);
    if (set == ConstraintSet::kSolve) {
      GaussSeidelSolver::active_set_of(problem_, lambda_, held_set_);
      held_valid_ = true;
    }
  }

  // Correction (eq. 4): +F on the needle, -F on the tissue, F = D lambda; dv += h A^-1 F.
  tissue_dv_ = tissue_dv_free_;
  Vec3 total = Vec3::Zero();
  double contact = 0.0;
  for (const auto& p : points_) {
    const Vec3 F = p.dirs.leftCols(p.rows) * lambda_.segment(p.first_row, p.rows);
    total += F;
    needle_dv_.noalias() += h * (p.needle_c * F);
    tissue_dv_.noalias() -= h * (cache_[p.cache].columns * F);
    if (p.kind == ConstraintPointKind::kContact) contact = lambda_[p.first_row];
  }

  // Integrate into `out` (a copy of `state` unless they are the same object).
  if (&out != &state) out = state;
  tissue_.integrate(out.tissue, tissue_dv_);
  advance_beam(beam, h, out.needle, needle_dv_, base_end);
  if (!out.tissue.x.allFinite() || !out.tissue.v.allFinite() || !out.needle.v.allFinite())
    throw NumericalError("step " + std::to_string(state.step) + ": non-finite positions or velocities");

  // Warm starts for the next step.
  for (const auto& p : points_) {
    const auto f = lambda_.segment(p.first_row, p.rows);
    if (p.kind == ConstraintPointKind::kShaft) out.shaft_points[p.shaft_index].force.head(p.rows) = f;
    if (p.kind == ConstraintPointKind::kTip) {
      if (p.rows == 3) out.tip_force = f;
      else out.tip_force = Eigen::Vector3d(0, 0, f[0]);
    }
  }
  out.contact_force = contact;

  // Puncture, depth, shaft points (docs/model.md#coupling): a punctured surface's contact point becomes
  // a shaft point (the first body's: the entry point depth is measured from); a new point every
  // spacing of depth (SimModel::shaft_spacing of the last point's tet) while the tip is inside a
  // body; points ahead of the tip go when the needle retracts; the tip constraint holds while the
  // tip is inside a body it entered.
  const auto& tets = M.tissue().mesh().tets;
  const Point* punctured_at = nullptr;
  for (const auto& p : points_)
    if (p.kind == ConstraintPointKind::kContact && contact > 0.0 && contact >= ins.puncture_force) punctured_at = &p;
  const bool first_entry = punctured_at && !out.punctured;
  if (first_entry) {
    out.shaft_points.assign(
        1, ShaftPoint{punctured_at->at, 0.0, 0.0, M.shaft_spacing(punctured_at->at.tet), Eigen::Vector3d::Zero()});
    out.punctured = true;
  }
  if (punctured_at) {
    out.tip_force.setZero();
    out.contact_force = 0.0;
    rep.punctured_now = true;
  }
  if (out.punctured) {
    const Vec3 entry = out.shaft_points.front().at.point(tets, out.tissue.x);
    const double s_entry = project_onto_beam(beam, out.needle, entry);
    out.depth = L - s_entry;
    // The projection stops at the tip: an entry point ahead of it has a negative depth.
    if (s_entry >= L) out.depth = -out.needle.tip_direction().dot(entry - out.needle.tip());
    if (first_entry) out.depth = std::max(out.depth, 0.0);  // the entry point is at the tip
    if (out.depth < -kPulledOut) {                          // pulled out completely
      out.punctured = false;
      out.shaft_points.clear();
      out.depth = 0.0;
      out.tip_body = -1;
    } else {
      out.depth = std::max(out.depth, 0.0);
      const int tip_body = punctured_at ? M.tissue().body_of_tet(punctured_at->at.tet) : tip_body_of(out, out.tip_body);
      if (tip_body != out.tip_body && !punctured_at) out.tip_force.setZero();  // left a body, or back in one
      out.tip_body = tip_body;
      // Retraction: a later body's entry point stays while the tip is still inside that body (its
      // surface tents out with the tip), so the body is not found and punctured again from inside.
      const auto body_of = [&](std::size_t i) { return M.tissue().body_of_tet(out.shaft_points[i].at.tet); };
      while (out.shaft_points.size() > 1 && out.shaft_points.back().created_at_depth > out.depth) {
        const std::size_t last = out.shaft_points.size() - 1;
        if (body_of(last) == out.tip_body && body_of(last - 1) != out.tip_body) break;
        out.shaft_points.pop_back();
      }
      if (punctured_at && !first_entry) {  // a later body's surface: its entry point
        const ShaftPoint& last = out.shaft_points.back();
        double grid = last.grid_depth;
        while (grid + last.spacing <= out.depth) grid += last.spacing;
        out.shaft_points.push_back(ShaftPoint{punctured_at->at, out.depth, grid, M.shaft_spacing(punctured_at->at.tet),
                                              Eigen::Vector3d::Zero()});
      }
      const double next = out.shaft_points.back().grid_depth + out.shaft_points.back().spacing;
      if (out.tip_body >= 0 && out.depth >= next) {
        const TetLocation at = locate_material(out, out.needle.tip());
        out.shaft_points.push_back(ShaftPoint{at, out.depth, next, M.shaft_spacing(at.tet), Eigen::Vector3d::Zero()});
      }
    }
  }
  out.t = state.t + h;
  out.step = state.step + 1;

  rep.mm_ms = mm_ms_;
  rep.fe_ms = fe_prepare_ms_ + sw.elapsed_ms();
  rep.refactorized = tissue_.stats().refactorized;
  rep.pcg_iterations = tissue_.stats().pcg_iterations;
  rep.compliance_points = compliance_points_;
  rep.n_constraints = problem_.rows();
  rep.n_points = static_cast<int>(points_.size());
  rep.solver_iterations = pgs.iterations;
  rep.solver_residual = pgs.residual;
  rep.solver_converged = pgs.converged;
  rep.base_force = total;
  rep.insertion_force = -total.dot(base_end.R.col(0));
  rep.contact_force = contact;
  return rep;
}

StepReport Simulator::step(SimState& state, const Pose& base_end) {
  prepare(state, base_end, FinishAt::kBaseEndOnly);
  return finish(state, base_end, state);
}

}  // namespace needlesteer::sim
