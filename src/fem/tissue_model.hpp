#pragma once
#include "core/layers.hpp"
// The immutable model of the tissue: one or several bodies (a liver and a skin layer), each with
// its own mesh, material and Dirichlet (fixed) nodes, merged into one block-diagonal system:
// body b owns a contiguous range of nodes and tets of the merged mesh and no element couples two
// bodies. So one factorization, one W = H A^-1 H^T and one correction serve every body (a
// vector of per-body systems would repeat each of those per body and gain nothing: the merged
// matrix is block diagonal and the sparse solver's ordering keeps the blocks apart).
// Built once, shared read-only by all trials and threads (std::shared_ptr<const TissueModel>).
//
// Vectors over all nodes are (3n), node-major (x0 y0 z0 x1 ...). The implicit system works on
// the free DOFs only: free node k has DOFs 3k..3k+2.
#include <Eigen/Core>
#include <vector>

#include "fem/material.hpp"
#include "fem/sparse_block_pattern.hpp"
#include "fem/tet_element.hpp"
#include "mesh/tet_mesh.hpp"

namespace needlesteer::fem {

/// One tissue body: its mesh, material and Dirichlet nodes (ids into its own mesh).
struct TissueBody {
  TetMesh mesh;
  TissueMaterial material;
  std::vector<int> fixed_nodes;
};

class TissueModel {
 public:
  /// One body. `fixed_nodes`: ids of the Dirichlet nodes (all 3 components fixed; may be empty).
  /// InputError on an invalid material, an out-of-range node id, or a degenerate mesh.
  TissueModel(TetMesh mesh, const TissueMaterial& material, const std::vector<int>& fixed_nodes);
  /// Several bodies, merged in order: body 0's nodes and tets first. Face tags are shared by
  /// name (each body's "x-" faces carry the same tag; a face's body is its nodes' body).
  explicit TissueModel(std::vector<TissueBody> bodies);

  /// The merged mesh of all bodies.
  const TetMesh& mesh() const { return mesh_; }
  int num_nodes() const { return mesh_.num_nodes(); }
  int num_tets() const { return mesh_.num_tets(); }
  int num_dofs() const { return 3 * num_nodes(); }
  int num_free_nodes() const { return static_cast<int>(free_nodes_.size()); }
  int num_free_dofs() const { return 3 * num_free_nodes(); }

  int num_bodies() const { return static_cast<int>(materials_.size()); }
  const TissueMaterial& material(int body = 0) const { return materials_[body]; }
  int body_of_node(int node) const { return node_body_[node]; }
  int body_of_tet(int tet) const { return tet_body_[tet]; }
  /// Body b's nodes are [first_node(b), first_node(b + 1)), its tets [first_tet(b), first_tet(b + 1)).
  int first_node(int body) const { return node_start_[body]; }
  int first_tet(int body) const { return tet_start_[body]; }

  const Eigen::VectorXd& rest_positions() const { return X0_; }  // (3n) m
  const std::vector<TetRest>& elements() const { return elements_; }
  const Eigen::VectorXd& lumped_mass() const { return mass_; }  // (n) kg per node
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
  std::vector<TissueMaterial> materials_;
  std::vector<int> node_body_, tet_body_, node_start_, tet_start_;
  Eigen::VectorXd X0_;
  std::vector<TetRest> elements_;
  Eigen::VectorXd mass_;
  std::vector<int> fixed_nodes_, free_nodes_, free_index_;
  SparseBlockPattern full_pattern_, free_pattern_;
};

}  // namespace needlesteer::fem
