#include "fem/sparse_solver.hpp"
#include "core/layers.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/error.hpp"

namespace needlesteer::fem {

// Supernodal factorizes fastest from the gel size up, but its OpenBLAS level-3 calls share one
// process-wide allocation mutex that parallel trials contend for, and factorizations are reused
// for 50 steps, so simplicial is the default up to 2000 unknowns; Eigen's LDL^T is kept for tiny
// systems, where CHOLMOD's per-call overhead dominates (timings:
// docs/results/2026-12-15-benchmarks.md#solver-choice).
constexpr int kSimplicialFromUnknowns = 500;
constexpr int kSupernodalFromUnknowns = 2000;

// The backends by their `linear_solver` names.
constexpr std::pair<SparseBackend, std::string_view> kBackendNames[] = {
    {SparseBackend::kEigenLdlt, "eigen-ldlt"},
    {SparseBackend::kCholmodSimplicial, "cholmod-simplicial"},
    {SparseBackend::kCholmodSupernodal, "cholmod-supernodal"}};

SparseBackend sparse_backend_from_name(std::string_view name, int num_unknowns) {
  if (name == "auto") {
    if (num_unknowns >= kSupernodalFromUnknowns) return SparseBackend::kCholmodSupernodal;
    return num_unknowns >= kSimplicialFromUnknowns ? SparseBackend::kCholmodSimplicial : SparseBackend::kEigenLdlt;
  }
  for (const auto& [backend, backend_name] : kBackendNames)
    if (name == backend_name) return backend;
  throw InputError("linear_solver", "unknown sparse solver \"" + std::string(name) +
                                        "\" (auto | eigen-ldlt | cholmod-simplicial | cholmod-supernodal)");
}

std::string_view sparse_backend_name(SparseBackend backend) {
  for (const auto& [b, name] : kBackendNames)
    if (b == backend) return name;
  return "?";
}

struct SparseSolver::Impl {
  // All read the lower triangle of the (fully stored) symmetric matrix.
  // CHOLMOD simplicial runs as LL^T so that an indefinite matrix is reported (CHOLMOD's LDL^T
  // would not pivot-check); Eigen's LDL^T is checked on its D.
  using EigenLdlt = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>;
  std::variant<EigenLdlt, Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower>,
               Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>>
      solver;
};

SparseSolver::SparseSolver(SparseBackend backend) : backend_(backend), impl_(std::make_unique<Impl>()) {
  switch (backend) {
    case SparseBackend::kEigenLdlt: impl_->solver.emplace<0>(); break;
    case SparseBackend::kCholmodSimplicial: impl_->solver.emplace<1>(); break;
    case SparseBackend::kCholmodSupernodal: impl_->solver.emplace<2>(); break;
  }
}

SparseSolver::~SparseSolver() = default;
SparseSolver::SparseSolver(SparseSolver&&) noexcept = default;
SparseSolver& SparseSolver::operator=(SparseSolver&&) noexcept = default;

void SparseSolver::analyze(const SparseMatrix& A) {
  std::visit([&](auto& s) { s.analyzePattern(A); }, impl_->solver);
  factorized_ = false;
}

void SparseSolver::factorize(const SparseMatrix& A) {
  const bool ok = std::visit(
      [&](auto& s) {
        s.factorize(A);
        if (s.info() != Eigen::Success) return false;
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, Impl::EigenLdlt>) return s.vectorD().minCoeff() > 0;
        return true;
      },
      impl_->solver);
  factorized_ = ok;
  if (!ok)
    throw NumericalError("sparse factorization failed (" + std::string(sparse_backend_name(backend_)) +
                         "): matrix not positive definite");
}

void SparseSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  NS_CHECK(factorized_, "SparseSolver::solve before factorize");
  std::visit([&](auto& s) { x = s.solve(b); }, impl_->solver);
}

void SparseSolver::solve_many(const Eigen::Ref<const Eigen::MatrixXd>& B, Eigen::Ref<Eigen::MatrixXd> X) const {
  NS_CHECK(factorized_, "SparseSolver::solve before factorize");
  std::visit([&](auto& s) { X = s.solve(B); }, impl_->solver);
}

}  // namespace needlesteer::fem
