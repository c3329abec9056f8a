#pragma once
// Linear static stiffness of the bonded-ball membrane: one linear contact bond (normal
// spring Kn and shear spring Ks, both carrying tension, no moment) per mesh edge, with
// ball translations AND rotations (6 dofs per ball), i.e. what a DEM dynamic relaxation of
// such bonds converges to under small displacements.
//
// Kinematics of a bond i -> j (unit normal n, centre distance L): the contact point sits at
// the middle of the centre line (PFC's convention for equal balls, lever arms a_i = a_j = L/2,
// equal to the ball radius when the balls touch), and its relative displacement is
//   delta = (u_j - u_i) - (a_i w_i + a_j w_j) x n,
// normal part delta_n = n . delta, shear part delta_s = delta - delta_n n. Energy
// 1/2 Kn delta_n^2 + 1/2 Ks |delta_s|^2 (Eq. 3 per bond). A rigid rotation (u = W x, w = W)
// gives delta = 0 exactly because a_i + a_j = L.
//
// Boundary bonds (mesh edges with a single triangle, i.e. the end rings) border half a unit
// cell; `boundary_bond_factor` scales their Kn and Ks. 1 (default) = every edge the same bond,
// as in the paper and in a DEM model; 1/2 = the half-cell share, which makes a flat lattice
// energy-equivalent triangle by triangle but, on a curved lattice with rotating balls, gives
// a larger end-row error (see docs/verification.md).
//
// Dofs: node i has [u_1 u_2 u_3 w_1 w_2 w_3] = components of its displacement and rotation
// in the node frame Q_i (columns of frames[i]), dof index 6 i + k.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "dem/area_term.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::dem {

inline constexpr int ball_dofs_per_node = 6;

struct BondNetworkParameters {
  double normal_stiffness = 0.0;  // N/m, Kn (Eq. 25)
  double shear_stiffness = 0.0;   // N/m, Ks (Eq. 25)
  double boundary_bond_factor = 1.0;
};

// Throws flexmem::Error for Kn <= 0, Ks < 0, a factor outside (0, 1] or a frame count mismatch.
Eigen::SparseMatrix<double> bond_network_stiffness(const meshes::SurfaceMesh& mesh, const BondNetworkParameters& p,
                                                   const std::vector<Eigen::Matrix3d>& frames);

// Energy of the bond network for global nodal displacements u and rotations w (J), straight
// from the bond kinematics above (an independent check of the assembled matrix).
double bond_network_energy(const meshes::SurfaceMesh& mesh, const BondNetworkParameters& p,
                           const std::vector<Eigen::Vector3d>& u, const std::vector<Eigen::Vector3d>& w);

// The membrane with the area term (dem/area_term.hpp): every triangle's pair-spring share,
// coupling and area term, same dofs as above; the rotations carry nothing (no shear springs),
// so their rows are zero and the caller eliminates them. Throws flexmem::Error for a frame
// count mismatch.
Eigen::SparseMatrix<double> area_term_network_stiffness(const meshes::SurfaceMesh& mesh,
                                                        const std::vector<AreaTerm>& terms,
                                                        const std::vector<Eigen::Matrix3d>& frames);

}  // namespace flexmem::dem
