#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "core/error.hpp"
#include "fem/sparse_solver.hpp"
#include "fem/tissue_forces.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::fem {
namespace {

TEST(SparseSolver, BackendsAgreeOnTissueSystem) {
  const TetMesh mesh = make_box_mesh(MeshConfig{});
  const TissueModel m(mesh, TissueMaterial{}, mesh.nodes_with_tag("x+"));
  std::vector<Mat3> R(m.num_tets(), Mat3::Identity());
  SparseMatrix A = m.free_pattern().make_matrix();
  assemble_free_system(m, R, 1.0, 0.02 * 0.12, A);
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(m.num_free_dofs(), 3);
  Eigen::MatrixXd ref;
  for (auto backend :
       {SparseBackend::kEigenLdlt, SparseBackend::kCholmodSimplicial, SparseBackend::kCholmodSupernodal}) {
    SparseSolver s(backend);
    s.analyze(A);
    s.factorize(A);
    Eigen::MatrixXd X(B.rows(), B.cols());
    s.solve_many(B, X);
    EXPECT_LT((A * X - B).norm(), 1e-10 * B.norm()) << sparse_backend_name(backend);
    Eigen::VectorXd x(B.rows());
    s.solve(B.col(1), x);
    EXPECT_LT((x - X.col(1)).norm(), 1e-12 * x.norm());
    if (ref.size() == 0) ref = X;
    else EXPECT_LT((X - ref).norm(), 1e-10 * ref.norm()) << sparse_backend_name(backend);
  }
}

TEST(SparseSolver, NotPositiveDefiniteIsNumericalError) {
  SparseMatrix A(2, 2);
  A.insert(0, 0) = 1.0;
  A.insert(1, 1) = -1.0;
  A.makeCompressed();
  for (auto backend : {SparseBackend::kEigenLdlt, SparseBackend::kCholmodSupernodal}) {
    SparseSolver s(backend);
    s.analyze(A);
    EXPECT_THROW(s.factorize(A), NumericalError) << sparse_backend_name(backend);
  }
}

TEST(SparseSolver, Names) {
  EXPECT_EQ(sparse_backend_from_name("cholmod-simplicial", 10), SparseBackend::kCholmodSimplicial);
  EXPECT_EQ(sparse_backend_from_name("auto", 100), SparseBackend::kEigenLdlt);
  EXPECT_EQ(sparse_backend_from_name("auto", 1000), SparseBackend::kCholmodSimplicial);
  EXPECT_EQ(sparse_backend_from_name("auto", 5000), SparseBackend::kCholmodSupernodal);
  EXPECT_THROW(sparse_backend_from_name("mumps", 10), InputError);
}

}  // namespace
}  // namespace needlesteer::fem
