#pragma once
// The immutable model of one tissue body: mesh, material, rest data of every element, lumped
// masses, Dirichlet (fixed) nodes and the free-DOF numbering, and the sparse patterns.
// Built once, shared read-only by all trials and threads (std::shared_ptr<const TissueModel>).
// Several tissue bodies (liver + skin) are several models, each with its own material.
//
// Vectors over all nodes are (3n), node-major (x0 y0 z0 x1 ...). The implicit system works on
// the free DOFs only: free node k has DOFs 3k..3k+2.
#include <Eigen/Core>
#include <vector>

#include "fem/material.hpp"
#include "fem/sparse_block_pattern.hpp"
#include "fem/tet_element.hpp"
#include "mesh/tet_mesh.hpp"

namespace needlesteer {

class TissueModel {
 public:
  /// `fixed_nodes`: ids of the Dirichlet nodes (all 3 components fixed; may be empty).
  /// InputError on an invalid material, an out-of-range node id, or a degenerate mesh.
  TissueModel(TetMesh mesh, const TissueMaterial& material, const std::vector<int>& fixed_nodes);

  const TetMesh& mesh() const { return mesh_; }
  const TissueMaterial& material() const { return material_; }
  int num_nodes() const { return mesh_.num_nodes(); }
  int num_tets() const { return mesh_.num_tets(); }
  int num_dofs() const { return 3 * num_nodes(); }
  int num_free_nodes() const { return static_cast<int>(free_nodes_.size()); }
  int num_free_dofs() const { return 3 * num_free_nodes(); }

  const Eigen::VectorXd& rest_positions() const { return X0_; }   // (3n) m
  const std::vector<TetRest>& elements() const { return elements_; }
  const Eigen::VectorXd& lumped_mass() const { return mass_; }      // (n) kg per node
  double total_mass() const { return mass_.sum(); }

  const std::vector<int>& fixed_nodes() const { return fixed_nodes_; }  // sorted
  const std::vector<int>& free_nodes() const { return free_nodes_; }    // sorted
  /// Free index of node i, or -1 for a fixed node.
  int free_index(int node) const { return free_index_[node]; }
  bool is_fixed(int node) const { return free_index_[node] < 0; }

  /// Pattern of the full (3n x 3n) stiffness, and of the free-DOF system matrix A.
  const SparseBlockPattern& full_pattern() const { return full_pattern_; }
  const SparseBlockPattern& free_pattern() const { return free_pattern_; }

  /// (3n) vector -> (3 n_free) vector of its free DOFs, and back (fixed DOFs untouched).
  void gather_free(const Eigen::Ref<const Eigen::VectorXd>& full, Eigen::Ref<Eigen::VectorXd> free) const;
  void scatter_free(const Eigen::Ref<const Eigen::VectorXd>& free, Eigen::Ref<Eigen::VectorXd> full) const;

 private:
  TetMesh mesh_;
  TissueMaterial material_;
  Eigen::VectorXd X0_;
  std::vector<TetRest> elements_;
  Eigen::VectorXd mass_;
  std::vector<int> fixed_nodes_, free_nodes_, free_index_;
  SparseBlockPattern full_pattern_, free_pattern_;
};

}  // namespace needlesteer
