#include "fem/verification_tissue.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "fem/tissue_forces.hpp"
#include "fem/tissue_model.hpp"
#include "fem/tissue_state.hpp"
#include "fem/tissue_static.hpp"
#include "fem/verification_tissue_bodies.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::fem {
namespace {

MeshConfig box(Vec3 size, int nx, int ny, int nz) {
  return {.size = size, .origin = Vec3::Zero(), .cells_x = nx, .cells_y = ny, .cells_z = nz};
}

TissueMaterial material(double E, double nu) { return {.young_modulus = E, .poisson_ratio = nu}; }

Eigen::VectorXd force_at(const TissueModel& model, const Eigen::VectorXd& x) {
  std::vector<Mat3> R;
  Eigen::VectorXd f;
  update_rotations(model, x, R);
  internal_force(model, x, R, f);
  return f;
}

// A random deformation of the rest shape (each coordinate moved up to `amplitude` m).
Eigen::VectorXd perturbed(const TissueModel& model, double amplitude, std::uint64_t stream) {
  Rng rng = Rng::for_trial(2024, stream, 0);
  Eigen::VectorXd x = model.rest_positions();
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += rng.uniform(-amplitude, amplitude);
  return x;
}

Eigen::VectorXd rigidly_moved(const Eigen::VectorXd& x, const Mat3& Q, const Vec3& t) {
  Eigen::VectorXd y(x.size());
  for (Eigen::Index i = 0; i < x.size() / 3; ++i) y.segment<3>(3 * i) = Q * x.segment<3>(3 * i) + t;
  return y;
}

Eigen::VectorXd rotate_vectors(const Eigen::VectorXd& f, const Mat3& Q) { return rigidly_moved(f, Q, Vec3::Zero()); }

void rigid_motion_rows(VerificationTable& table) {
  const TissueModel model(make_box_mesh(box({0.03, 0.02, 0.02}, 3, 2, 2)), material(10e3, 0.45), {});
  const Mat3 Q = so3_exp(Vec3(0.7, -1.1, 2.3));
  const Vec3 t(0.11, -0.05, 0.3);
  const Eigen::VectorXd xd = perturbed(model, 1e-3, 1);
  const Eigen::VectorXd fd = force_at(model, xd);
  const double ref = fd.norm();
  const Eigen::VectorXd f_moved = force_at(model, rigidly_moved(xd, Q, t));
  table.push_back({"tissue: rigid motion of a deformed shape, |f(Qx+t) - Q f(x)| / |f(x)|", 0.0,
                   (f_moved - rotate_vectors(fd, Q)).norm() / ref, 1e-9});
  const Eigen::VectorXd f_rest = force_at(model, rigidly_moved(model.rest_positions(), Q, t));
  table.push_back({"tissue: rigid motion of the rest shape, |f| / |f(deformed)|", 0.0, f_rest.norm() / ref, 1e-9});
}

// Bar 10:1 clamped at x-, traction sigma on x+; strains measured in the middle (Saint-Venant).
void uniaxial_rows(VerificationTable& table) {
  const double E = 10e3, nu = 0.3, sigma = 50.0, L = 0.1, w = 0.01;
  const int nx = 20;
  TetMesh mesh = make_box_mesh(box({L, w, w}, nx, 2, 2));
  const std::vector<int> clamp = mesh.nodes_with_tag("x-");
  const int tag = mesh.tag_id("x+");
  const TissueModel model(mesh, material(E, nu), clamp);
  Eigen::VectorXd f_ext = Eigen::VectorXd::Zero(model.num_dofs());
  for (const BoundaryFace& f : model.mesh().faces) {
    if (f.tag != tag) continue;
    const Vec3 a = model.mesh().nodes[f.nodes[0]], b = model.mesh().nodes[f.nodes[1]],
               c = model.mesh().nodes[f.nodes[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    for (int id : f.nodes) f_ext[3 * id] += sigma * area / 3.0;
  }
  TissueState state = TissueState::at_rest(model);
  if (!solve_static(model, state, f_ext).converged)
    throw NumericalError("tissue verification: static solve did not converge");
  auto plane_mean_ux = [&](double xp) {
    double s = 0;
    int n = 0;
    for (int i = 0; i < model.num_nodes(); ++i)
      if (std::abs(model.mesh().nodes[i].x() - xp) < 1e-9) {
        s += state.x[3 * i] - xp;
        ++n;
      }
    return s / n;
  };
  const double x1 = 0.3 * L, x2 = 0.7 * L, xm = 0.5 * L;
  const double eps_x = (plane_mean_ux(x2) - plane_mean_ux(x1)) / (x2 - x1);
  // Lateral strain: width change of the middle cross-section along y and z.
  double ylo = 1e9, yhi = -1e9, zlo = 1e9, zhi = -1e9;
  for (int i = 0; i < model.num_nodes(); ++i)
    if (std::abs(model.mesh().nodes[i].x() - xm) < 1e-9) {
      ylo = std::min(ylo, state.x[3 * i + 1]);
      yhi = std::max(yhi, state.x[3 * i + 1]);
      zlo = std::min(zlo, state.x[3 * i + 2]);
      zhi = std::max(zhi, state.x[3 * i + 2]);
    }
  const double eps_lat = 0.5 * ((yhi - ylo) + (zhi - zlo)) / w - 1.0;
  // Reached 6.2e-5 (E) and 3.1e-5 (nu): E x 1.01 or nu x 1.01 fails.
  table.push_back({"tissue: uniaxial tension, E = sigma / eps_x (Pa)", E, sigma / eps_x, 1e-3});
  table.push_back({"tissue: uniaxial tension, nu = -eps_lat / eps_x", nu, -eps_lat / eps_x, 5e-4});
}

// Boundary nodes on a homogeneous deformation x = F X + c (F = rotation * stretch); the
// interior nodes (randomly displaced first, so the mesh is irregular) must land on it exactly.
void patch_test_rows(VerificationTable& table) {
  TetMesh mesh = make_box_mesh(box({0.03, 0.03, 0.03}, 3, 3, 3));
  std::vector<int> boundary;
  for (const BoundaryFace& f : mesh.faces) boundary.insert(boundary.end(), f.nodes.begin(), f.nodes.end());
  std::sort(boundary.begin(), boundary.end());
  boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
  Rng rng = Rng::for_trial(2024, 2, 0);
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (!std::binary_search(boundary.begin(), boundary.end(), i))
      for (int a = 0; a < 3; ++a) mesh.nodes[i][a] += rng.uniform(-2e-3, 2e-3);
  const TissueModel model(mesh, material(10e3, 0.4), boundary);
  Mat3 S;
  S << 1.02, 0.005, -0.01, 0.005, 0.97, 0.008, -0.01, 0.008, 1.01;
  const Mat3 F = so3_exp(Vec3(0.1, 0.25, -0.15)) * S;
  const Vec3 c(0.001, -0.002, 0.0005);
  TissueState state = TissueState::at_rest(model);
  Eigen::VectorXd targets(3 * boundary.size());
  for (std::size_t k = 0; k < boundary.size(); ++k) targets.segment<3>(3 * k) = F * mesh.nodes[boundary[k]] + c;
  state.set_fixed_targets(targets);
  // Start the interior near (not on) the answer: prescribing a 0.3 rad boundary rotation onto
  // the rest interior would invert the boundary elements.
  Rng noise = Rng::for_trial(2024, 5, 0);
  for (int i : model.free_nodes())
    for (int a = 0; a < 3; ++a) state.x[3 * i + a] = (F * mesh.nodes[i] + c)[a] + noise.uniform(-1e-3, 1e-3);
  TissueStaticOptions opt;
  opt.tolerance = 1e-13;
  opt.max_iterations = 100;
  if (!solve_static(model, state, Eigen::VectorXd::Zero(model.num_dofs()), opt).converged)
    throw NumericalError("tissue verification: static solve did not converge");
  double err = 0, disp = 0;
  for (int i : model.free_nodes()) {
    const Vec3 exact = F * mesh.nodes[i] + c;
    err = std::max(err, (state.x.segment<3>(3 * i) - exact).norm());
    disp = std::max(disp, (exact - mesh.nodes[i]).norm());
  }
  table.push_back({"tissue: constant-strain patch test, max |x - (F X + c)| / max |u|", 0.0, err / disp, 1e-10});
}

// A block clamped at its base z = 0 hanging under its own weight along -z, nu = 0: the exact
// solution is u = (0, 0, w(z)), w = -(rho g / E) (L z - z^2 / 2), top u_top = -rho g L^2 / (2 E)
// (sigma_zz = E w' is the only stress, the sides are free of traction). For this discretization
// the mean of u_z over each node plane z_j equals w(z_j) exactly (linear problem): tested with
// v = (0, 0, hat_j(z)), which the layered mesh holds, the Galerkin equations involve only those
// plane means (with nu = 0 only sigma_zz works on v, and the divergence theorem over each layer
// of cells leaves the plane integrals of u_z), and they are the 1D linear-element equations of
// a bar whose plane loads (the lumped masses summed over a plane: a layer's mass split in half)
// are the consistent ones, for which those elements are exact at the nodes. A single node is
// not: the lumped masses differ from node to node in a plane (a tet's mass goes to its 4
// nodes), so the top centre is off by 3.8e-2, 2.6e-2, 1.2e-2, 4.3e-3 at 2, 4, 8, 16 cells.
// Reached: 5.8e-6 (cube, 4^3 cells, the profile 5.8e-6) and 3.3e-5 (3 x 2 x 5 cells): the
// corotational model's geometric nonlinearity (the base strain is 2%; g / 100 gives 100x less).
// E x 1.01 or the density x 1.01 fails every row (9.9e-3 and 1.0e-2). This replaces a cube loaded
// across its clamp (gravity along -x, clamp z-), a stubby shear-bending case with no closed-form
// answer that was checked by ratios of its own refinements only.
void gravity_column_rows(VerificationTable& table) {
  const double E = 20e3, rho = 1000.0, g = 9.81;
  struct Case {
    Vec3 size;
    int nx, ny, nz;
    double tolerance;
    bool profile;
  };
  for (const Case& c :
       {Case{{0.04, 0.04, 0.04}, 4, 4, 4, 5e-5, true}, Case{{0.03, 0.02, 0.04}, 3, 2, 5, 3e-4, false}}) {
    TissueMaterial m = material(E, 0.0);
    m.density = rho;
    TetMesh column = make_box_mesh(box(c.size, c.nx, c.ny, c.nz));
    const std::vector<int> base = column.nodes_with_tag("z-");
    const TissueModel model(std::move(column), m, base);
    TissueState state = TissueState::at_rest(model);
    if (!solve_static(model, state, gravity_force(model, Vec3(0, 0, -g))).converged)
      throw NumericalError("tissue verification: static solve did not converge");
    // Plane means: each triangle of plane j is the top face of one tet below it.
    const double L = c.size.z(), h = L / c.nz;
    std::vector<double> integral(c.nz + 1, 0.0), area(c.nz + 1, 0.0);
    const auto& X = model.mesh().nodes;
    for (const Tet& t : model.mesh().tets)
      for (int apex = 0; apex < 4; ++apex) {
        std::array<int, 3> f{};
        for (int a = 0, k = 0; a < 4; ++a)
          if (a != apex) f[k++] = t[a];
        const double z = X[f[0]].z();
        if (std::abs(X[f[1]].z() - z) > 1e-12 || std::abs(X[f[2]].z() - z) > 1e-12 || X[t[apex]].z() > z) continue;
        const auto j = static_cast<std::size_t>(std::lround(z / h));
        const double A = 0.5 * (X[f[1]] - X[f[0]]).cross(X[f[2]] - X[f[0]]).norm();
        for (int id : f) integral[j] += A * (state.x[3 * id + 2] - X[id].z()) / 3.0;
        area[j] += A;
      }
    auto w = [&](double z) { return -rho * g / E * (L * z - z * z / 2); };
    const std::string mesh = std::to_string(c.nx) + "x" + std::to_string(c.ny) + "x" + std::to_string(c.nz);
    table.push_back({"tissue: column under its own weight (" + mesh + ", nu 0), mean top u_z vs -rho g L^2 / 2E (m)",
                     w(L), integral[c.nz] / area[c.nz], c.tolerance});
    if (!c.profile) continue;
    double err = 0;
    for (int j = 1; j <= c.nz; ++j) err = std::max(err, std::abs(integral[j] / area[j] - w(j * h)));
    table.push_back(
        {"tissue: column under its own weight (" + mesh + "), max |mean u_z - w(z)| / |u_top| over node planes", 0.0,
         err / std::abs(w(L)), c.tolerance});
  }
}

// K w against the central difference of f along w, at a strongly rotated, slightly strained
// state: K = R K0 R^T neglects dR/dx, which is O(strain) relative, so strain 1e-6 here.
void stiffness_fd_rows(VerificationTable& table) {
  const TissueModel model(make_box_mesh(box({0.03, 0.02, 0.02}, 3, 2, 2)), material(10e3, 0.45), {});
  const Mat3 Q = so3_exp(Vec3(0.4, 0.9, -0.6));
  const Eigen::VectorXd x = rigidly_moved(perturbed(model, 1e-8, 3), Q, Vec3(0.01, 0, 0));
  Eigen::VectorXd w = perturbed(model, 1.0, 4) - model.rest_positions();
  std::vector<Mat3> R;
  update_rotations(model, x, R);
  SparseMatrix K = model.full_pattern().make_matrix();
  assemble_stiffness(model, R, K);
  const Eigen::VectorXd Kw = K * w;
  const double eps = 1e-7;
  const Eigen::VectorXd fd = -(force_at(model, x + eps * w) - force_at(model, x - eps * w)) / (2 * eps);
  table.push_back(
      {"tissue: K w vs -(f(x + e w) - f(x - e w)) / 2e, relative", 0.0, (Kw - fd).norm() / fd.norm(), 1e-4});
}

}  // namespace

VerificationTable verify_tissue() {
  VerificationTable table;
  rigid_motion_rows(table);
  uniaxial_rows(table);
  patch_test_rows(table);
  gravity_column_rows(table);
  stiffness_fd_rows(table);
  add_tissue_bodies_rows(table);
  return table;
}

}  // namespace needlesteer::fem
