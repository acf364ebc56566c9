#include "fem/beam_interpolation.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>

#include "fem/beam_element.hpp"

namespace needlesteer::fem {
namespace {

struct Local {
  int e;
  double xi;
};

Local locate(const BeamModel& model, double s) {
  const double t = std::clamp(s, 0.0, model.length()) / model.element_length();
  const int e = std::min(static_cast<int>(t), model.elements() - 1);
  return {e, t - e};
}

// Hermite shape functions for the end rotations and their xi-derivatives.
struct Shape {
  double n2, n4, dn2, dn4;
};
Shape shape(double xi) {
  return {xi - 2 * xi * xi + xi * xi * xi, xi * xi * xi - xi * xi, 1 - 4 * xi + 3 * xi * xi, 3 * xi * xi - 2 * xi};
}

// Centreline in the element frame relative to node a (m).
Vec3 local_position(const ElementFrame& f, double xi, const Shape& h) {
  const double l = f.chord;
  return {xi * l, l * (h.n2 * f.theta_a.z() + h.n4 * f.theta_b.z()),
          -l * (h.n2 * f.theta_a.y() + h.n4 * f.theta_b.y())};
}

// The centreline point in element loc.e (m).
Vec3 centreline_position(const BeamState& state, const Local& loc, const Shape& h) {
  const ElementFrame& f = state.frames[loc.e];
  return state.x[loc.e] + f.R * local_position(f, loc.xi, h);
}

// The centreline point at s and its first two s-derivatives (m, -, 1/m).
struct CentrelinePoint {
  Vec3 p, dp, ddp;
};
CentrelinePoint centreline_point(const BeamModel& model, const BeamState& state, double s) {
  const Local loc = locate(model, s);
  const ElementFrame& f = state.frames[loc.e];
  const Shape h = shape(loc.xi);
  const double l = f.chord, ds = 1.0 / model.element_length();  // d xi / d s
  const double d2n2 = 6 * loc.xi - 4, d2n4 = 6 * loc.xi - 2;
  CentrelinePoint c;
  c.p = centreline_position(state, loc, h);
  c.dp = (ds * l) * (f.R * Vec3(1, h.dn2 * f.theta_a.z() + h.dn4 * f.theta_b.z(),
                                -(h.dn2 * f.theta_a.y() + h.dn4 * f.theta_b.y())));
  c.ddp = (ds * ds * l) *
          (f.R * Vec3(0, d2n2 * f.theta_a.z() + d2n4 * f.theta_b.z(), -(d2n2 * f.theta_a.y() + d2n4 * f.theta_b.y())));
  return c;
}

double distance2(const BeamModel& model, const BeamState& state, double s, const Vec3& y) {
  const Local loc = locate(model, s);
  return (centreline_position(state, loc, shape(loc.xi)) - y).squaredNorm();
}

}  // namespace

BeamPoint beam_point(const BeamModel& model, const BeamState& state, double s) {
  const Local loc = locate(model, s);
  const ElementFrame& f = state.frames[loc.e];
  const Shape h = shape(loc.xi);
  BeamPoint p;
  p.element = loc.e;
  p.xi = loc.xi;
  p.position = centreline_position(state, loc, h);
  const double l = f.chord;
  const Vec3 dt(l, l * (h.dn2 * f.theta_a.z() + h.dn4 * f.theta_b.z()),
                -l * (h.dn2 * f.theta_a.y() + h.dn4 * f.theta_b.y()));
  p.tangent = (f.R * dt).normalized();
  return p;
}

BeamPointJacobian beam_point_jacobian(const BeamModel& model, const BeamState& state, double s) {
  const Local loc = locate(model, s);
  const int e = loc.e;
  const ElementFrame& f = state.frames[e];
  const ElementJacobians jac = element_jacobians(f, state.R[e], state.R[e + 1]);
  const Shape h = shape(loc.xi);
  const double l = f.chord;
  const Vec3 pl = local_position(f, loc.xi, h);
  // d(local position) / d(deformational DOFs [u, theta_a, theta_b]); u changes the chord l.
  Eigen::Matrix<double, 3, 7> D = Eigen::Matrix<double, 3, 7>::Zero();
  D.col(0) = pl / l;
  D(2, 2) = -l * h.n2;  // theta_a,y
  D(1, 3) = l * h.n2;   // theta_a,z
  D(2, 5) = -l * h.n4;  // theta_b,y
  D(1, 6) = l * h.n4;   // theta_b,z
  BeamPointJacobian out;
  out.node_a = e;
  out.J = -skew(f.R * pl) * jac.spin + f.R * D * jac.B;
  out.J.block<3, 3>(0, 0) += Mat3::Identity();
  return out;
}

void BeamPointJacobian::add_to_free(Eigen::Ref<Eigen::MatrixXd> H) const {
  for (int k = 0; k < 2; ++k) {
    const int node = node_a + k;
    if (node == 0) continue;
    H.block(0, 6 * (node - 1), 3, 6) += J.block<3, 6>(0, 6 * k);
  }
}

void BeamPointJacobian::add_to_full(Eigen::Ref<Eigen::MatrixXd> H) const { H.block(0, 6 * node_a, 3, 12) += J; }

Eigen::Matrix<double, 3, Eigen::Dynamic> beam_point_jacobian_free(const BeamModel& model, const BeamState& state,
                                                                  double s) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> H = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.free_dofs());
  beam_point_jacobian(model, state, s).add_to_free(H);
  return H;
}

double project_onto_beam(const BeamModel& model, const BeamState& state, const Vec3& y) {
  // Coarse search over samples of every element, then Newton on d/ds |p(s) - y|^2 / 2 =
  // (p - y) . p' inside the bracket around the best sample, bisecting where a Newton step would
  // leave it (the bracket may straddle an element end, where p' is only continuous up to the
  // discretization). Newton replaced a golden-section search: the same point to round-off in
  // 4-6 evaluations instead of about 55 (docs/results/2026-12-25-stress-form-step.md).
  constexpr int kSamples = 8;
  const double L = model.length();
  const double ds = model.element_length() / kSamples;
  const int n = model.elements() * kSamples;
  double best_s = 0, best_d = distance2(model, state, 0.0, y);
  for (int k = 1; k <= n; ++k) {
    const double s = k * ds;
    const double d = distance2(model, state, s, y);
    if (d < best_d) best_d = d, best_s = s;
  }
  double a = std::max(0.0, best_s - ds), b = std::min(L, best_s + ds);
  double s = best_s;
  for (int it = 0; it < 60 && b - a > 1e-13 * L; ++it) {
    const CentrelinePoint c = centreline_point(model, state, s);
    const Vec3 r = c.p - y;
    const double slope = r.dot(c.dp);
    if (slope == 0) break;
    (slope > 0 ? b : a) = s;  // the minimum lies on the downhill side of s
    const double curvature = c.dp.squaredNorm() + r.dot(c.ddp);
    double next = curvature > 0 ? s - slope / curvature : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    const double step = std::abs(next - s);
    s = next;
    if (step <= 1e-15 * L) break;
  }
  // The ends are candidates too (a bracket at an end converges to it only approximately).
  double out = s, dout = distance2(model, state, s, y);
  for (double end : {0.0, L})
    if (distance2(model, state, end, y) < dout) out = end, dout = distance2(model, state, end, y);
  return out;
}

}  // namespace needlesteer::fem
