#pragma once
// Sparse symmetric positive-definite solve with CHOLMOD (supernodal Cholesky through
// Eigen's CholmodSupport), plus the static solve with prescribed dofs that both membrane
// models use (the ball-network matrix from dem/ goes through the same path).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "linalg/block_sparse.hpp"
#include "linalg/dirichlet.hpp"

namespace flexmem::linalg {

// Fill-reducing ordering. metis (nested dissection) is the fast one for surface meshes;
// automatic lets CHOLMOD try AMD and METIS and keep the better (slower analysis).
enum class Ordering { automatic, amd, metis };

class CholeskySolver {
 public:
  explicit CholeskySolver(Ordering ordering = Ordering::metis);
  ~CholeskySolver();
  CholeskySolver(const CholeskySolver&) = delete;
  CholeskySolver& operator=(const CholeskySolver&) = delete;

  // Throws flexmem::Error if K is not positive definite (an unrestrained mechanism).
  // With `groups` (group[i] = mesh node of dof i, dofs of a node contiguous or not) and the
  // metis ordering, the nested dissection runs on the node graph, ~b^2 times smaller than the
  // dof graph, and the node order is expanded to the dofs.
  void factorize(const SparseMatrix& stiffness, const std::vector<int>* groups = nullptr);
  double analyse_seconds() const { return analyse_seconds_; }
  double factorize_seconds() const { return factorize_seconds_; }
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Ordering ordering_;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation_;  // identity unless grouped
  bool permuted_ = false;
  double analyse_seconds_ = 0.0, factorize_seconds_ = 0.0;
};

struct StaticSolution {
  Eigen::VectorXd displacements;    // all dofs, prescribed ones at their values
  std::vector<int> prescribed_dofs;
  Eigen::VectorXd reactions;        // at prescribed_dofs
  double residual = 0.0;            // ||K_ff u_f - f_f|| / ||f_f||
  double analyse_seconds = 0.0, factorize_seconds = 0.0, solve_seconds = 0.0;
};

// K u = f (K symmetric, full storage) with the prescribed dofs eliminated exactly.
StaticSolution solve_static(const SparseMatrix& stiffness, const Eigen::VectorXd& load,
                            const std::vector<PrescribedDof>& prescribed,
                            Ordering ordering = Ordering::metis, int dofs_per_node = 1);

}  // namespace flexmem::linalg
