#include "fem/tissue_model.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace needlesteer::fem {
namespace {

void check_material(const TissueMaterial& m, const std::string& body) {
  if (!(m.young_modulus > 0)) throw InputError("tissue.young_modulus", body + "must be positive");
  if (!(m.poisson_ratio > -1 && m.poisson_ratio < 0.5))
    throw InputError("tissue.poisson_ratio", body + "must be in (-1, 0.5)");
  if (!(m.density > 0)) throw InputError("tissue.density", body + "must be positive");
  if (!(m.rayleigh_mass >= 0) || !(m.rayleigh_stiffness >= 0))
    throw InputError("tissue", body + "Rayleigh damping coefficients must be >= 0");
}

std::vector<TissueBody> one_body(TetMesh mesh, const TissueMaterial& material, const std::vector<int>& fixed) {
  std::vector<TissueBody> bodies(1);
  bodies[0] = {std::move(mesh), material, fixed};
  return bodies;
}

}  // namespace

TissueModel::TissueModel(TetMesh mesh, const TissueMaterial& material, const std::vector<int>& fixed_nodes)
    : TissueModel(one_body(std::move(mesh), material, fixed_nodes)) {}

TissueModel::TissueModel(std::vector<TissueBody> bodies) {
  if (bodies.empty()) throw InputError("tissue", "no tissue body");
  // Merge: body b's node ids shifted by the nodes before it; face tags unified by name.
  std::vector<int> fixed;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    TissueBody& body = bodies[b];
    const std::string which = bodies.size() > 1 ? "body " + std::to_string(b) + ": " : "";
    check_material(body.material, which);
    body.mesh.validate(bodies.size() > 1 ? "tissue mesh (body " + std::to_string(b) + ")" : "tissue mesh");
    const int offset = mesh_.num_nodes(), n = body.mesh.num_nodes();
    for (int id : body.fixed_nodes) {
      if (id < 0 || id >= n)
        throw InputError("tissue", which + "fixed node id " + std::to_string(id) + " out of range");
      fixed.push_back(id + offset);
    }
    node_start_.push_back(offset);
    tet_start_.push_back(mesh_.num_tets());
    materials_.push_back(body.material);
    mesh_.nodes.insert(mesh_.nodes.end(), body.mesh.nodes.begin(), body.mesh.nodes.end());
    node_body_.insert(node_body_.end(), n, static_cast<int>(b));
    for (Tet t : body.mesh.tets) {
      for (int& id : t) id += offset;
      mesh_.tets.push_back(t);
    }
    tet_body_.insert(tet_body_.end(), body.mesh.tets.size(), static_cast<int>(b));
    std::vector<int> tag_map;  // body tag id -> merged tag id
    for (const std::string& name : body.mesh.tag_names) {
      const auto it = std::find(mesh_.tag_names.begin(), mesh_.tag_names.end(), name);
      tag_map.push_back(static_cast<int>(it - mesh_.tag_names.begin()));
      if (it == mesh_.tag_names.end()) mesh_.tag_names.push_back(name);
    }
    for (BoundaryFace f : body.mesh.faces) {
      f.tag = tag_map[static_cast<std::size_t>(f.tag)];
      for (int& id : f.nodes) id += offset;
      mesh_.faces.push_back(f);
    }
  }
  node_start_.push_back(mesh_.num_nodes());
  tet_start_.push_back(mesh_.num_tets());

  const int n = mesh_.num_nodes();
  X0_.resize(3 * n);
  for (int i = 0; i < n; ++i) X0_.segment<3>(3 * i) = mesh_.nodes[i];

  elements_.reserve(mesh_.tets.size());
  mass_ = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < mesh_.num_tets(); ++e) {
    const Tet& t = mesh_.tets[e];
    const TissueMaterial& m = materials_[tet_body_[e]];
    elements_.push_back(make_tet_rest({mesh_.nodes[t[0]], mesh_.nodes[t[1]], mesh_.nodes[t[2]], mesh_.nodes[t[3]]},
                                      m.young_modulus, m.poisson_ratio));
    for (int id : t) mass_[id] += m.density * elements_.back().volume / 4.0;
  }

  fixed_nodes_ = std::move(fixed);
  std::sort(fixed_nodes_.begin(), fixed_nodes_.end());
  fixed_nodes_.erase(std::unique(fixed_nodes_.begin(), fixed_nodes_.end()), fixed_nodes_.end());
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

}  // namespace needlesteer::fem
