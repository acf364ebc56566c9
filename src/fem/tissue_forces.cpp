#include "fem/tissue_forces.hpp"
#include "core/layers.hpp"

#include <string>

#include "core/error.hpp"

namespace needlesteer::fem {
namespace {

inline std::array<Vec3, 4> element_positions(const Eigen::VectorXd& x, const Tet& t) {
  return {x.segment<3>(3 * t[0]), x.segment<3>(3 * t[1]), x.segment<3>(3 * t[2]), x.segment<3>(3 * t[3])};
}

// V sigma(H) = V (lambda tr(H) I + mu (H + H^T)): (K0 u)_a = V sigma(H) g_a for H = sum_b u_b g_b^T.
inline Mat3 volume_stress(const TetRest& rest, const Mat3& H) {
  const double vmu = rest.volume * rest.mu;
  Mat3 s = vmu * (H + H.transpose());
  s.diagonal().array() += rest.volume * rest.lambda * H.trace();
  return s;
}

// y_a += P g_a for the element's four nodes.
inline void add_nodal(const TetRest& rest, const Mat3& P, const Tet& t, Eigen::VectorXd& y) {
  const Mat3 PG = P * rest.Dm_inv.transpose();  // columns P g_1, P g_2, P g_3
  y.segment<3>(3 * t[1]) += PG.col(0);
  y.segment<3>(3 * t[2]) += PG.col(1);
  y.segment<3>(3 * t[3]) += PG.col(2);
  y.segment<3>(3 * t[0]) -= PG.rowwise().sum();
}

}  // namespace

void update_rotations(const TissueModel& model, const Eigen::VectorXd& x, std::vector<Mat3>& R) {
  NS_CHECK(x.size() == model.num_dofs(), "update_rotations: x size != 3n");
  R.resize(model.num_tets());
  const auto& tets = model.mesh().tets;
  for (int e = 0; e < model.num_tets(); ++e) {
    const Mat3 F = deformation_gradient(model.elements()[e], element_positions(x, tets[e]));
    if (!F.allFinite()) throw NumericalError("tissue: non-finite position in element " + std::to_string(e));
    try {
      R[e] = polar_rotation(F);
    } catch (const NumericalError& err) {
      throw NumericalError("tissue element " + std::to_string(e) + ": " + err.what());
    }
  }
}

void internal_force(const TissueModel& model, const Eigen::VectorXd& x, const std::vector<Mat3>& R,
                    Eigen::VectorXd& f) {
  // f_e = -R K0 (R^T x_e - X_e): the rotated-frame displacement gradient is R^T F - I.
  f.setZero(model.num_dofs());
  const auto& tets = model.mesh().tets;
  for (int e = 0; e < model.num_tets(); ++e) {
    const TetRest& rest = model.elements()[e];
    Mat3 H = R[e].transpose() * deformation_gradient(rest, element_positions(x, tets[e]));
    H.diagonal().array() -= 1.0;
    add_nodal(rest, -(R[e] * volume_stress(rest, H)), tets[e], f);
  }
}

void stiffness_multiply(const TissueModel& model, const std::vector<Mat3>& R, const Eigen::VectorXd& w,
                        Eigen::VectorXd& y) {
  y.setZero(model.num_dofs());
  const auto& tets = model.mesh().tets;
  for (int e = 0; e < model.num_tets(); ++e) {
    const TetRest& rest = model.elements()[e];
    // The gradient of the field w over the tet, as F is that of x.
    const Mat3 H = R[e].transpose() * deformation_gradient(rest, element_positions(w, tets[e]));
    add_nodal(rest, R[e] * volume_stress(rest, H), tets[e], y);
  }
}

namespace {

// scale_of(e): the factor of element e's stiffness. Block (a, b) of R K0 R^T is
// V (lambda r_a r_b^T + mu r_b r_a^T + mu (g_a . g_b) I) with r = R g, and block (b, a) its transpose.
template <class ScaleOf>
void add_rotated_stiffness(const TissueModel& model, const SparseBlockPattern& pattern, const std::vector<Mat3>& R,
                           const ScaleOf& scale_of, SparseMatrix& M) {
  for (int e = 0; e < model.num_tets(); ++e) {
    const TetRest& rest = model.elements()[e];
    const double s = scale_of(e) * rest.volume;
    const double sl = s * rest.lambda, sm = s * rest.mu;
    std::array<Vec3, 4> r;
    for (int a = 0; a < 4; ++a) r[a] = R[e] * rest.grad[a];
    for (int a = 0; a < 4; ++a)
      for (int b = a; b < 4; ++b) {
        Mat3 B = sl * r[a] * r[b].transpose() + sm * r[b] * r[a].transpose();
        B.diagonal().array() += sm * rest.grad[a].dot(rest.grad[b]);
        pattern.add_block(M, e, a, b, B);
        if (b != a) pattern.add_block(M, e, b, a, B.transpose());
      }
  }
}

// mass_of(node): the factor of the node's lumped mass (skipped when `with_mass` is false).
template <class ScaleOf, class MassOf>
void fill_free_system(const TissueModel& model, const std::vector<Mat3>& R, const ScaleOf& scale_of, bool with_mass,
                      const MassOf& mass_of, SparseMatrix& A) {
  NS_CHECK(A.rows() == model.num_free_dofs(), "assemble_free_system: A not from free_pattern()");
  std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), 0.0);
  add_rotated_stiffness(model, model.free_pattern(), R, scale_of, A);
  if (with_mass)
    for (int k = 0; k < model.num_free_nodes(); ++k) {
      const int i = model.free_nodes()[k];
      const double m = mass_of(i) * model.lumped_mass()[i];
      for (int c = 0; c < 3; ++c) model.free_pattern().add_diagonal(A, k, c, m);
    }
}

}  // namespace

void assemble_stiffness(const TissueModel& model, const std::vector<Mat3>& R, SparseMatrix& K) {
  NS_CHECK(K.rows() == model.num_dofs() && K.nonZeros() > 0, "assemble_stiffness: K not from full_pattern()");
  std::fill(K.valuePtr(), K.valuePtr() + K.nonZeros(), 0.0);
  add_rotated_stiffness(
      model, model.full_pattern(), R, [](int) { return 1.0; }, K);
}

void assemble_free_system(const TissueModel& model, const std::vector<Mat3>& R, double mass_scale,
                          double stiffness_scale, SparseMatrix& A) {
  fill_free_system(
      model, R, [&](int) { return stiffness_scale; }, mass_scale != 0, [&](int) { return mass_scale; }, A);
}

void assemble_free_system(const TissueModel& model, const std::vector<Mat3>& R, const std::vector<BodyScales>& scales,
                          SparseMatrix& A) {
  NS_CHECK(static_cast<int>(scales.size()) == model.num_bodies(), "assemble_free_system: one scale pair per body");
  fill_free_system(
      model, R, [&](int e) { return scales[model.body_of_tet(e)].stiffness; }, true,
      [&](int i) { return scales[model.body_of_node(i)].mass; }, A);
}

Eigen::VectorXd gravity_force(const TissueModel& model, const Vec3& g) {
  Eigen::VectorXd f(model.num_dofs());
  for (int i = 0; i < model.num_nodes(); ++i) f.segment<3>(3 * i) = model.lumped_mass()[i] * g;
  return f;
}

double strain_energy(const TissueModel& model, const Eigen::VectorXd& x, const std::vector<Mat3>& R) {
  const auto& tets = model.mesh().tets;
  const Eigen::VectorXd& X0 = model.rest_positions();
  double energy = 0;
  Vec12 u;
  for (int e = 0; e < model.num_tets(); ++e) {
    const Tet& t = tets[e];
    for (int a = 0; a < 4; ++a)
      u.segment<3>(3 * a) = R[e].transpose() * x.segment<3>(3 * t[a]) - X0.segment<3>(3 * t[a]);
    energy += 0.5 * u.dot(model.elements()[e].K0 * u);
  }
  return energy;
}

}  // namespace needlesteer::fem
