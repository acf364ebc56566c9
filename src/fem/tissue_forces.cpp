#include "fem/tissue_forces.hpp"
#include "core/layers.hpp"

#include <string>

#include "core/error.hpp"

namespace needlesteer::fem {
namespace {

inline std::array<Vec3, 4> element_positions(const Eigen::VectorXd& x, const Tet& t) {
  return {x.segment<3>(3 * t[0]), x.segment<3>(3 * t[1]), x.segment<3>(3 * t[2]), x.segment<3>(3 * t[3])};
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
  f.setZero(model.num_dofs());
  const auto& tets = model.mesh().tets;
  const Eigen::VectorXd& X0 = model.rest_positions();
  Vec12 u;
  for (int e = 0; e < model.num_tets(); ++e) {
    const Tet& t = tets[e];
    const Mat3 Rt = R[e].transpose();
    for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = Rt * x.segment<3>(3 * t[a]) - X0.segment<3>(3 * t[a]);
    const Vec12 fe = model.elements()[e].K0 * u;
    for (int a = 0; a < 4; ++a) f.segment<3>(3 * t[a]) -= R[e] * fe.segment<3>(3 * a);
  }
}

void stiffness_multiply(const TissueModel& model, const std::vector<Mat3>& R, const Eigen::VectorXd& w,
                        Eigen::VectorXd& y) {
  y.setZero(model.num_dofs());
  const auto& tets = model.mesh().tets;
  Vec12 u;
  for (int e = 0; e < model.num_tets(); ++e) {
    const Tet& t = tets[e];
    const Mat3 Rt = R[e].transpose();
    for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = Rt * w.segment<3>(3 * t[a]);
    const Vec12 ke = model.elements()[e].K0 * u;
    for (int a = 0; a < 4; ++a) y.segment<3>(3 * t[a]) += R[e] * ke.segment<3>(3 * a);
  }
}

namespace {

// scale_of(e): the factor of element e's stiffness.
template <class ScaleOf>
void add_rotated_stiffness(const TissueModel& model, const SparseBlockPattern& pattern, const std::vector<Mat3>& R,
                           const ScaleOf& scale_of, SparseMatrix& M) {
  for (int e = 0; e < model.num_tets(); ++e) {
    const Mat12& K0 = model.elements()[e].K0;
    const Mat3 Rs = scale_of(e) * R[e];
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const Mat3 B = Rs * K0.block<3, 3>(3 * a, 3 * b) * R[e].transpose();
        pattern.add_block(M, e, a, b, B);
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
