#pragma once
// Dirichlet (prescribed-dof) conditions by exact elimination: the free dofs solve
// K_ff u_f = f_f - K_fc u_c on a reduced matrix that no longer contains the prescribed dofs
// (no penalty, no fill from them in the factorisation); reactions come from the original K.
#include <Eigen/Core>
#include <vector>

#include "linalg/block_sparse.hpp"

namespace flexmem::linalg {

struct PrescribedDof {
  int dof = 0;
  double value = 0.0;
};

struct ReducedSystem {
  SparseMatrix stiffness;        // K_ff
  Eigen::VectorXd load;          // f_f - K_fc u_c
  std::vector<int> free_dofs;    // reduced index -> full dof
  std::vector<int> fixed_dofs;   // in the order given
  Eigen::VectorXd fixed_values;  // u_c
};

// Throws flexmem::Error for an out-of-range or repeated dof. K must be symmetric (full storage).
ReducedSystem reduce(const SparseMatrix& stiffness, const Eigen::VectorXd& load,
                     const std::vector<PrescribedDof>& prescribed);

// Full solution vector from the reduced one.
Eigen::VectorXd expand(const ReducedSystem& reduced, const Eigen::VectorXd& free_solution, int dofs);

// Reaction at each fixed dof, (K u - f)_c, in the order of reduced.fixed_dofs.
Eigen::VectorXd reactions(const SparseMatrix& stiffness, const Eigen::VectorXd& load, const ReducedSystem& reduced,
                          const Eigen::VectorXd& solution);

}  // namespace flexmem::linalg
