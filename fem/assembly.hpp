#pragma once
// Global static stiffness of a triangulated membrane (CST) or flat shell (CST + DKT).
//
// Nodal dofs are components in a per-node frame Q_i (columns: normal, circumferential,
// axial for a cylinder; any orthonormal right-handed frame works) so that symmetry and
// support conditions are single dofs:
//   membrane: 3 per node, u = Q [u_1 u_2 u_3]
//   shell:    5 per node, u as above plus the rotation theta = phi_2 Q.col(1) + phi_3 Q.col(2).
// The shell node has no rotation about its normal (the drilling dof): a flat facet has no
// stiffness for it, so instead of a fictitious spring it is simply not a dof (the classical
// 5-dof shell node; column 0 of Q must be the nodal normal).
#include <Eigen/Core>
#include <vector>

#include "linalg/block_sparse.hpp"
#include "fem/membrane_material.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::fem {

using NodeFrames = std::vector<Eigen::Matrix3d>;

inline constexpr int membrane_dofs_per_node = 3;
inline constexpr int shell_dofs_per_node = 5;

// Identity frames (global x, y, z components).
NodeFrames global_frames(int node_count);

linalg::SparseMatrix assemble_membrane_stiffness(const meshes::SurfaceMesh& mesh, const MembraneMaterial& material,
                                         const NodeFrames& frames);

linalg::SparseMatrix assemble_shell_stiffness(const meshes::SurfaceMesh& mesh, const MembraneMaterial& material,
                                      const NodeFrames& frames);

// Total membrane strain energy 1/2 u^T K u computed element by element (check quantity), J.
double membrane_strain_energy(const meshes::SurfaceMesh& mesh, const MembraneMaterial& material,
                              const std::vector<Eigen::Vector3d>& displacements);

}  // namespace flexmem::fem
