#pragma once
// Symmetric sparse matrix with dense b x b node blocks on a known node graph, assembled
// straight into compressed storage (no triplet list: a 70k-node ball network would need
// ~30 M triplets).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace flexmem::linalg {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices

class BlockSparseBuilder {
 public:
  // adjacency[i] = sorted neighbours of node i (without i); block = dofs per node.
  BlockSparseBuilder(const std::vector<std::vector<int>>& adjacency, int block);

  // Adds M (block x block) to the block (row node i, column node j); i, j must be neighbours or equal.
  void add(int i, int j, const Eigen::MatrixXd& M);

  // Hands over the assembled matrix (the builder is empty afterwards).
  SparseMatrix build();
  int block() const { return block_; }

 private:
  int block_;
  std::vector<std::vector<int>> columns_;  // sorted row nodes of each column node (incl. itself)
  std::vector<long long> base_;             // first value index of each column node
  SparseMatrix matrix_;                     // pattern set up front, values accumulated in place
};

}  // namespace flexmem::linalg
