#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "fem/tissue_forces.hpp"
#include "fem/tissue_static.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::fem {
namespace {

TissueModel small_model(std::vector<int> fixed = {}) {
  MeshConfig c;
  c.size = {0.03, 0.02, 0.02};
  c.origin = Vec3::Zero();
  c.cells_x = 3;
  c.cells_y = 2;
  c.cells_z = 2;
  return TissueModel(make_box_mesh(c), TissueMaterial{}, fixed);
}

Eigen::VectorXd deformed(const TissueModel& m, double amp) {
  Rng rng = Rng::for_trial(7, 7, 7);
  Eigen::VectorXd x = m.rest_positions();
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += rng.uniform(-amp, amp);
  return x;
}

TEST(TissueModel, LumpedMassIsTotalMass) {
  const TissueModel m = small_model();
  EXPECT_NEAR(m.total_mass(), TissueMaterial{}.density * 0.03 * 0.02 * 0.02, 1e-12);
  EXPECT_EQ(m.num_free_nodes(), m.num_nodes());
}

TEST(TissueModel, RejectsBadInput) {
  MeshConfig c;
  TissueMaterial bad;
  bad.poisson_ratio = 0.5;
  EXPECT_THROW(TissueModel(make_box_mesh(c), bad, {}), InputError);
  EXPECT_THROW(TissueModel(make_box_mesh(c), TissueMaterial{}, {100000}), InputError);
}

TEST(TissueForces, ForceIsMinusEnergyGradientAtSmallStrain) {
  // f = -dE/dx up to the neglected dR/dx terms; at rotation-free small strain both agree.
  const TissueModel m = small_model();
  const Eigen::VectorXd x = deformed(m, 1e-6);
  std::vector<Mat3> R;
  update_rotations(m, x, R);
  Eigen::VectorXd f;
  internal_force(m, x, R, f);
  ASSERT_GT(f.norm(), 0);
  const double e = 1e-9;
  double max_err = 0;
  for (int i = 0; i < m.num_dofs(); i += 7) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += e;
    xm[i] -= e;
    std::vector<Mat3> Rp, Rm;
    update_rotations(m, xp, Rp);
    update_rotations(m, xm, Rm);
    const double g = (strain_energy(m, xp, Rp) - strain_energy(m, xm, Rm)) / (2 * e);
    max_err = std::max(max_err, std::abs(-g - f[i]));
  }
  EXPECT_LT(max_err, 1e-4 * f.cwiseAbs().maxCoeff());
}

TEST(TissueForces, AssembledStiffnessMatchesMatrixFreeAndIsPsd) {
  const TissueModel m = small_model();
  const Eigen::VectorXd x = deformed(m, 1e-3);
  std::vector<Mat3> R;
  update_rotations(m, x, R);
  SparseMatrix K = m.full_pattern().make_matrix();
  assemble_stiffness(m, R, K);
  const Eigen::VectorXd w = deformed(m, 1.0) - m.rest_positions();
  Eigen::VectorXd y;
  stiffness_multiply(m, R, w, y);
  ASSERT_GT(y.norm(), 0);
  EXPECT_LT((K * w - y).norm(), 1e-12 * y.norm());
  const Eigen::MatrixXd Kd(K);
  EXPECT_LT((Kd - Kd.transpose()).norm(), 1e-12 * Kd.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kd);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-10 * eig.eigenvalues().maxCoeff());
  // Refill in place: same values, no change of the pattern.
  const int* inner = K.innerIndexPtr();
  assemble_stiffness(m, R, K);
  EXPECT_EQ(inner, K.innerIndexPtr());
  EXPECT_LT((K * w - y).norm(), 1e-12 * y.norm());
}

// The element loops use the stress form (tet_element.hpp); the reference here is the 12x12 rest
// stiffness K0 itself: f_e = -R K0 (R^T x_e - X_e) and K_e = R K0 R^T, under a large rotation.
TEST(TissueForces, StressFormEqualsTheRotatedRestStiffness) {
  const TissueModel m = small_model();
  const Mat3 Q = Eigen::AngleAxisd(0.9, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  const Eigen::VectorXd strained = deformed(m, 1e-3);
  Eigen::VectorXd x(m.num_dofs());
  for (int i = 0; i < m.num_nodes(); ++i) x.segment<3>(3 * i) = Q * strained.segment<3>(3 * i) + Vec3(0.1, -0.2, 0.3);
  std::vector<Mat3> R;
  update_rotations(m, x, R);
  Eigen::VectorXd f_ref = Eigen::VectorXd::Zero(m.num_dofs());
  Eigen::MatrixXd K_ref = Eigen::MatrixXd::Zero(m.num_dofs(), m.num_dofs());
  for (int e = 0; e < m.num_tets(); ++e) {
    const Tet& t = m.mesh().tets[e];
    Eigen::Matrix<double, 12, 12> Rb = Eigen::Matrix<double, 12, 12>::Zero();
    Vec12 xe, Xe;
    for (int a = 0; a < 4; ++a) {
      Rb.block<3, 3>(3 * a, 3 * a) = R[e];
      xe.segment<3>(3 * a) = x.segment<3>(3 * t[a]);
      Xe.segment<3>(3 * a) = m.rest_positions().segment<3>(3 * t[a]);
    }
    const Vec12 fe = -Rb * m.elements()[e].K0 * (Rb.transpose() * xe - Xe);
    const Mat12 Ke = Rb * m.elements()[e].K0 * Rb.transpose();
    for (int a = 0; a < 4; ++a) {
      f_ref.segment<3>(3 * t[a]) += fe.segment<3>(3 * a);
      for (int b = 0; b < 4; ++b) K_ref.block<3, 3>(3 * t[a], 3 * t[b]) += Ke.block<3, 3>(3 * a, 3 * b);
    }
  }
  Eigen::VectorXd f;
  internal_force(m, x, R, f);
  ASSERT_GT(f_ref.norm(), 0);
  EXPECT_LT((f - f_ref).norm(), 1e-10 * f_ref.norm());
  SparseMatrix K = m.full_pattern().make_matrix();
  assemble_stiffness(m, R, K);
  EXPECT_LT((Eigen::MatrixXd(K) - K_ref).norm(), 1e-12 * K_ref.norm());
  const Eigen::VectorXd w = deformed(m, 1.0) - m.rest_positions();
  Eigen::VectorXd y;
  stiffness_multiply(m, R, w, y);
  EXPECT_LT((y - K_ref * w).norm(), 1e-12 * y.norm());
}

TEST(TissueForces, InvertedElementIsNumericalError) {
  const TissueModel m = small_model();
  Eigen::VectorXd x = m.rest_positions();
  const Tet& t = m.mesh().tets[5];
  x.segment<3>(3 * t[3]) = 2 * x.segment<3>(3 * t[0]) - x.segment<3>(3 * t[3]);  // reflect a node through another
  std::vector<Mat3> R;
  try {
    update_rotations(m, x, R);
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("element"), std::string::npos);
  }
}

}  // namespace
}  // namespace needlesteer::fem

namespace needlesteer::fem {
namespace {

// solve_static converges under a small load: the residual's round-off floor (about eps x
// stiffness x coordinate size) is above a tolerance relative to a 0.01 N load, so without an
// absolute floor every Newton iteration ran and `converged` stayed false.
TEST(TissueStatic, SmallLoadsConvergeInAFewIterations) {
  const TetMesh mesh = make_box_mesh(MeshConfig{});  // the default 12 x 8 x 8 cm gel, 960 tets
  std::vector<int> bottom;
  for (int i = 0; i < static_cast<int>(mesh.nodes.size()); ++i)
    if (mesh.nodes[static_cast<size_t>(i)].y() < -0.04 + 1e-9) bottom.push_back(i);
  const TissueModel model(mesh, TissueMaterial{}, bottom);
  for (double load : {1e-2, 1e-5}) {
    Eigen::VectorXd f_ext = Eigen::VectorXd::Zero(model.num_dofs());
    int top = 0;
    for (int i = 0; i < model.num_nodes(); ++i)
      if (mesh.nodes[static_cast<size_t>(i)].y() > 0.04 - 1e-9) ++top;
    for (int i = 0; i < model.num_nodes(); ++i)
      if (mesh.nodes[static_cast<size_t>(i)].y() > 0.04 - 1e-9) f_ext[3 * i] = load / top;  // shear the top face
    TissueState state = TissueState::at_rest(model);
    const TissueStaticResult r = solve_static(model, state, f_ext);
    EXPECT_TRUE(r.converged) << load << " N: residual " << r.residual;
    EXPECT_LE(r.iterations, 6) << load;
    // Linear response: the top moves in proportion to the load (guard: the load was applied).
    EXPECT_GT((state.x - model.rest_positions()).cwiseAbs().maxCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace needlesteer::fem
