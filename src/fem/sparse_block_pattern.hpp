#pragma once
#include "core/layers.hpp"
// Fixed sparsity pattern of a node-block (3x3) symmetric matrix assembled from tets, over a
// subset of "active" nodes (all nodes for K, the free nodes for the implicit system A).
// The pattern is built once; per element and node pair (a, b) it stores where the 3x3 block
// lives in the compressed column storage, so assembly writes values in place (no allocation,
// no search). Both triangles are stored (A x products use the full matrix; the direct solvers
// read one triangle).
#include <Eigen/SparseCore>
#include <array>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace needlesteer::fem {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class SparseBlockPattern {
 public:
  SparseBlockPattern() = default;
  /// node_to_block[i]: block index of node i in the matrix, or -1 for an inactive node.
  SparseBlockPattern(const std::vector<Tet>& tets, const std::vector<int>& node_to_block, int num_blocks);

  /// A matrix with this pattern, all values zero ((3 * num_blocks) square).
  SparseMatrix make_matrix() const;
  int size() const { return 3 * num_blocks_; }

  /// Adds the 3x3 block `B` at element e's local node pair (a, b) into M's values.
  /// M must come from make_matrix(). Does nothing when either node is inactive.
  template <class Block>
  void add_block(SparseMatrix& M, int e, int a, int b, const Block& B) const {
    const int pair = 16 * e + 4 * a + b;
    const int off = offset_[pair];
    if (off < 0) return;
    const int col0 = 3 * block_of_[pair];
    double* values = M.valuePtr();
    const int* outer = M.outerIndexPtr();
    for (int c = 0; c < 3; ++c) {
      double* v = values + outer[col0 + c] + off;
      v[0] += B(0, c);
      v[1] += B(1, c);
      v[2] += B(2, c);
    }
  }
  /// Adds `d` to the diagonal of M at block k, component c.
  void add_diagonal(SparseMatrix& M, int k, int c, double d) const;

 private:
  int num_blocks_ = 0;
  std::vector<int> adj_start_, adj_;  // CSR: sorted row blocks of each block column
  std::vector<int>
      offset_;  // (16 * num_tets): offset of row 3*block(a) inside column 3*block(b)'s entries, -1 inactive
  std::vector<int> block_of_;     // (16 * num_tets): block index of node b (column), for the pair (a, b)
  std::vector<int> diag_offset_;  // (num_blocks): offset of the diagonal block's first row inside its column
};

}  // namespace needlesteer::fem
