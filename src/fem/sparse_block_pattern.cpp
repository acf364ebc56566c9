#include "fem/sparse_block_pattern.hpp"
#include "core/layers.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace needlesteer::fem {

SparseBlockPattern::SparseBlockPattern(const std::vector<Tet>& tets, const std::vector<int>& node_to_block,
                                       int num_blocks)
    : num_blocks_(num_blocks) {
  // Block adjacency (including the diagonal), sorted: the row blocks of each block column.
  std::vector<std::vector<int>> adj(num_blocks);
  for (const Tet& t : tets)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const int ra = node_to_block[t[a]], cb = node_to_block[t[b]];
        if (ra >= 0 && cb >= 0) adj[cb].push_back(ra);
      }
  adj_start_.assign(num_blocks + 1, 0);
  for (int b = 0; b < num_blocks; ++b) {
    auto& rows = adj[b];
    rows.push_back(b);
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    adj_start_[b + 1] = adj_start_[b] + static_cast<int>(rows.size());
  }
  adj_.reserve(adj_start_[num_blocks]);
  for (const auto& rows : adj) adj_.insert(adj_.end(), rows.begin(), rows.end());

  auto position = [&](int col_block, int row_block) {
    const auto first = adj_.begin() + adj_start_[col_block], last = adj_.begin() + adj_start_[col_block + 1];
    const auto it = std::lower_bound(first, last, row_block);
    NS_CHECK(it != last && *it == row_block, "SparseBlockPattern: block missing");
    return static_cast<int>(it - first);
  };
  offset_.assign(16 * tets.size(), -1);
  block_of_.assign(16 * tets.size(), -1);
  for (std::size_t e = 0; e < tets.size(); ++e)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const int ra = node_to_block[tets[e][a]], cb = node_to_block[tets[e][b]];
        if (ra < 0 || cb < 0) continue;
        offset_[16 * e + 4 * a + b] = 3 * position(cb, ra);
        block_of_[16 * e + 4 * a + b] = cb;
      }
  diag_offset_.resize(num_blocks);
  for (int b = 0; b < num_blocks; ++b) diag_offset_[b] = 3 * position(b, b);
}

SparseMatrix SparseBlockPattern::make_matrix() const {
  const int n = size();
  SparseMatrix M(n, n);
  const int nnz = 9 * adj_start_[num_blocks_];
  M.resizeNonZeros(nnz);
  int* outer = M.outerIndexPtr();
  int* inner = M.innerIndexPtr();
  int k = 0;
  for (int b = 0; b < num_blocks_; ++b)
    for (int c = 0; c < 3; ++c) {
      outer[3 * b + c] = k;
      for (int j = adj_start_[b]; j < adj_start_[b + 1]; ++j)
        for (int r = 0; r < 3; ++r) inner[k++] = 3 * adj_[j] + r;
    }
  outer[n] = k;
  std::fill(M.valuePtr(), M.valuePtr() + nnz, 0.0);
  return M;
}

void SparseBlockPattern::add_diagonal(SparseMatrix& M, int k, int c, double d) const {
  M.valuePtr()[M.outerIndexPtr()[3 * k + c] + diag_offset_[k] + c] += d;
}

}  // namespace needlesteer::fem
