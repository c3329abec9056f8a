#include "linalg/block_sparse.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

#include "core/error.hpp"

namespace flexmem::linalg {

BlockSparseBuilder::BlockSparseBuilder(const std::vector<std::vector<int>>& adjacency, int block)
    : block_(block), columns_(adjacency.size()), base_(adjacency.size() + 1, 0) {
  const long long b2 = static_cast<long long>(block) * block;
  for (std::size_t j = 0; j < adjacency.size(); ++j) {
    columns_[j] = adjacency[j];
    columns_[j].insert(std::lower_bound(columns_[j].begin(), columns_[j].end(), static_cast<int>(j)),
                       static_cast<int>(j));
    base_[j + 1] = base_[j] + b2 * static_cast<long long>(columns_[j].size());
  }
  if (base_.back() > std::numeric_limits<int>::max()) throw Error("stiffness matrix too large for 32-bit indices");
  const int n = static_cast<int>(columns_.size()) * block_;
  matrix_.resize(n, n);
  matrix_.resizeNonZeros(static_cast<Eigen::Index>(base_.back()));
  int* outer = matrix_.outerIndexPtr();
  int* inner = matrix_.innerIndexPtr();
  for (std::size_t j = 0; j < columns_.size(); ++j) {
    const int m = static_cast<int>(columns_[j].size());
    for (int c = 0; c < block_; ++c) {
      const long long start = base_[j] + static_cast<long long>(c) * m * block_;
      outer[j * block_ + c] = static_cast<int>(start);
      for (int p = 0; p < m; ++p)
        for (int r = 0; r < block_; ++r) inner[start + p * block_ + r] = columns_[j][p] * block_ + r;
    }
  }
  outer[n] = static_cast<int>(base_.back());
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + base_.back(), 0.0);
}

void BlockSparseBuilder::add(int i, int j, const Eigen::MatrixXd& M) {
  const auto& col = columns_[j];
  const auto it = std::lower_bound(col.begin(), col.end(), i);
  assert(it != col.end() && *it == i);
  const long long p = it - col.begin(), m = static_cast<long long>(col.size());
  for (int c = 0; c < block_; ++c) {
    double* v = matrix_.valuePtr() + base_[j] + c * m * block_ + p * block_;
    for (int r = 0; r < block_; ++r) v[r] += M(r, c);
  }
}

SparseMatrix BlockSparseBuilder::build() { return std::move(matrix_); }

}  // namespace flexmem::linalg
