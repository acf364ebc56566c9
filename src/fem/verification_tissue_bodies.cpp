#include "fem/verification_tissue_bodies.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "fem/tissue_forces.hpp"
#include "fem/tissue_model.hpp"
#include "fem/tissue_state.hpp"
#include "fem/tissue_static.hpp"
#include "fem/tissue_system.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::fem {
namespace {

TetMesh box(Vec3 origin, Vec3 size, int nx, int ny, int nz) {
  return make_box_mesh({.size = size, .origin = origin, .cells_x = nx, .cells_y = ny, .cells_z = nz});
}

TissueMaterial material(double E, double nu, double density, double alpha, double beta) {
  return {
      .young_modulus = E, .poisson_ratio = nu, .density = density, .rayleigh_mass = alpha, .rayleigh_stiffness = beta};
}

// Two different bodies: a soft block clamped at y- and a stiffer, lighter, more damped slab
// clamped at x+, side by side (disjoint).
std::vector<TissueBody> two_bodies() {
  TetMesh a = box(Vec3(0, 0, 0), Vec3(0.04, 0.03, 0.03), 4, 3, 3);
  TetMesh b = box(Vec3(0.05, 0, 0), Vec3(0.01, 0.03, 0.03), 2, 3, 3);
  std::vector<int> fa = a.nodes_with_tag("y-"), fb = b.nodes_with_tag("x+");
  std::vector<TissueBody> bodies(2);
  bodies[0] = {std::move(a), material(8e3, 0.4, 1000, 0.1, 0.1), std::move(fa)};
  bodies[1] = {std::move(b), material(20e3, 0.3, 900, 0.5, 0.02), std::move(fb)};
  return bodies;
}

// n implicit Euler steps under gravity from rest; the final positions.
Eigen::VectorXd steps_under_gravity(const std::shared_ptr<const TissueModel>& model, int n, bool exact) {
  TissueSolverOptions o;
  o.refactor_every = exact ? 1 : 1000;
  o.refactor_rotation_threshold = 10.0;
  o.pcg_tolerance = 1e-14;
  TissueSystem sys(model, o, 0.02);
  TissueState s = TissueState::at_rest(*model);
  for (int k = 0; k < n; ++k) {
    sys.assemble(s, Vec3(0, -9.81, 0));
    sys.integrate(s, sys.solve_free_motion());
  }
  return s.x;
}

Eigen::VectorXd static_sag(const std::shared_ptr<const TissueModel>& model) {
  TissueState s = TissueState::at_rest(*model);
  TissueStaticOptions o;
  o.tolerance = 1e-13;
  if (!solve_static(*model, s, gravity_force(*model, Vec3(0, -9.81, 0)), o).converged)
    throw NumericalError("two-body verification: static solve did not converge");
  return s.x;
}

// Largest |x_merged - x_alone| over both bodies relative to the largest displacement.
template <class Run>
double merged_vs_alone(const Run& run) {
  const std::vector<TissueBody> bodies = two_bodies();
  auto merged = std::make_shared<const TissueModel>(bodies);
  const Eigen::VectorXd xm = run(merged);
  double err = 0, disp = 0;
  for (int b = 0; b < 2; ++b) {
    auto alone = std::make_shared<const TissueModel>(std::vector<TissueBody>{bodies[static_cast<size_t>(b)]});
    const Eigen::VectorXd xa = run(alone);
    const Eigen::Index first = 3 * merged->first_node(b), count = 3 * alone->num_nodes();
    err = std::max(err, (xm.segment(first, count) - xa).cwiseAbs().maxCoeff());
    disp = std::max(disp, (xa - alone->rest_positions()).cwiseAbs().maxCoeff());
  }
  return disp > 0 ? err / disp : 1.0;
}

// Two bars (10:1, clamped at x-, traction sigma on x+) in one model; E of each from the strain
// between 30% and 70% of its length.
void uniaxial_rows(VerificationTable& table) {
  const double E[2] = {10e3, 25e3}, nu = 0.3, sigma = 50.0, L = 0.1, w = 0.01;
  std::vector<TissueBody> bodies(2);
  for (int b = 0; b < 2; ++b) {
    TetMesh m = box(Vec3(0, 2.0 * w * b, 0), Vec3(L, w, w), 20, 2, 2);
    std::vector<int> clamp = m.nodes_with_tag("x-");
    bodies[static_cast<size_t>(b)] = {std::move(m), material(E[b], nu, 1000, 0.1, 0.1), std::move(clamp)};
  }
  const TissueModel model(std::move(bodies));
  const TetMesh& mesh = model.mesh();
  const int tag = mesh.tag_id("x+");
  Eigen::VectorXd f_ext = Eigen::VectorXd::Zero(model.num_dofs());
  for (const BoundaryFace& f : mesh.faces) {
    if (f.tag != tag) continue;
    const Vec3 a = mesh.nodes[f.nodes[0]], b = mesh.nodes[f.nodes[1]], c = mesh.nodes[f.nodes[2]];
    for (int id : f.nodes) f_ext[3 * id] += sigma * 0.5 * (b - a).cross(c - a).norm() / 3.0;
  }
  TissueState state = TissueState::at_rest(model);
  if (!solve_static(model, state, f_ext).converged)
    throw NumericalError("two-body verification: static solve did not converge");
  for (int b = 0; b < 2; ++b) {
    auto plane_mean_ux = [&](double xp) {
      double s = 0;
      int n = 0;
      for (int i = model.first_node(b); i < model.first_node(b + 1); ++i)
        if (std::abs(mesh.nodes[i].x() - xp) < 1e-9) {
          s += state.x[3 * i] - xp;
          ++n;
        }
      return s / n;
    };
    const double eps = (plane_mean_ux(0.7 * L) - plane_mean_ux(0.3 * L)) / (0.4 * L);
    table.push_back(
        {b == 0 ? "tissue, two bodies: uniaxial E of body 0 (Pa)" : "tissue, two bodies: uniaxial E of body 1 (Pa)",
         E[b], sigma / eps, 1e-3});  // reached 6.2e-5
  }
}

}  // namespace

void add_tissue_bodies_rows(VerificationTable& table) {
  table.push_back(
      {"tissue, two bodies (consistency, same code): 50 exact implicit steps vs each alone, max |dx| / max |u|", 0.0,
       merged_vs_alone([](const auto& m) { return steps_under_gravity(m, 50, true); }), 1e-10});
  table.push_back(
      {"tissue, two bodies (consistency, same code): 50 steps with PCG reuse vs each alone, max |dx| / max |u|", 0.0,
       merged_vs_alone([](const auto& m) { return steps_under_gravity(m, 50, false); }), 1e-10});
  table.push_back(
      {"tissue, two bodies (consistency, same code): static sag under gravity vs each alone, max |dx| / max |u|", 0.0,
       merged_vs_alone([](const auto& m) { return static_sag(m); }), 1e-10});
  uniaxial_rows(table);
}

}  // namespace needlesteer::fem
