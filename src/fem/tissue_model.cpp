#include "fem/tissue_model.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace needlesteer {

TissueModel::TissueModel(TetMesh mesh, const TissueMaterial& material, const std::vector<int>& fixed_nodes)
    : mesh_(std::move(mesh)), material_(material) {
  const auto& m = material_;
  if (!(m.young_modulus > 0)) throw InputError("tissue.young_modulus", "must be positive");
  if (!(m.poisson_ratio > -1 && m.poisson_ratio < 0.5)) throw InputError("tissue.poisson_ratio", "must be in (-1, 0.5)");
  if (!(m.density > 0)) throw InputError("tissue.density", "must be positive");
  if (!(m.rayleigh_mass >= 0) || !(m.rayleigh_stiffness >= 0))
    throw InputError("tissue", "Rayleigh damping coefficients must be >= 0");
  mesh_.validate("tissue mesh");

  const int n = mesh_.num_nodes();
  X0_.resize(3 * n);
  for (int i = 0; i < n; ++i) X0_.segment<3>(3 * i) = mesh_.nodes[i];

  elements_.reserve(mesh_.tets.size());
  mass_ = Eigen::VectorXd::Zero(n);
  for (const Tet& t : mesh_.tets) {
    elements_.push_back(make_tet_rest({mesh_.nodes[t[0]], mesh_.nodes[t[1]], mesh_.nodes[t[2]], mesh_.nodes[t[3]]},
                                      m.young_modulus, m.poisson_ratio));
    for (int id : t) mass_[id] += m.density * elements_.back().volume / 4.0;
  }

  fixed_nodes_ = fixed_nodes;
  std::sort(fixed_nodes_.begin(), fixed_nodes_.end());
  fixed_nodes_.erase(std::unique(fixed_nodes_.begin(), fixed_nodes_.end()), fixed_nodes_.end());
  for (int id : fixed_nodes_)
    if (id < 0 || id >= n) throw InputError("tissue", "fixed node id " + std::to_string(id) + " out of range");
  free_index_.assign(n, 0);
  for (int id : fixed_nodes_) free_index_[id] = -1;
  for (int i = 0; i < n; ++i)
    if (free_index_[i] >= 0) {
      free_index_[i] = static_cast<int>(free_nodes_.size());
      free_nodes_.push_back(i);
    }

  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  full_pattern_ = SparseBlockPattern(mesh_.tets, all, n);
  free_pattern_ = SparseBlockPattern(mesh_.tets, free_index_, num_free_nodes());
}

void TissueModel::gather_free(const Eigen::Ref<const Eigen::VectorXd>& full, Eigen::Ref<Eigen::VectorXd> free) const {
  for (int k = 0; k < num_free_nodes(); ++k) free.segment<3>(3 * k) = full.segment<3>(3 * free_nodes_[k]);
}

void TissueModel::scatter_free(const Eigen::Ref<const Eigen::VectorXd>& free, Eigen::Ref<Eigen::VectorXd> full) const {
  for (int k = 0; k < num_free_nodes(); ++k) full.segment<3>(3 * free_nodes_[k]) = free.segment<3>(3 * k);
}

}  // namespace needlesteer
