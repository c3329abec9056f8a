#include "dem/bond_network_stiffness.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "linalg/block_sparse.hpp"

namespace flexmem::dem {
namespace {

using Matrix12 = Eigen::Matrix<double, 12, 12>;

void check(const meshes::SurfaceMesh& mesh, const BondNetworkParameters& p, std::size_t frames) {
  std::ostringstream msg;
  if (!(p.normal_stiffness > 0.0) || !std::isfinite(p.normal_stiffness)) {
    msg << "normal_stiffness = " << p.normal_stiffness << " N/m must be > 0";
  } else if (!(p.shear_stiffness >= 0.0) || !std::isfinite(p.shear_stiffness)) {
    msg << "shear_stiffness = " << p.shear_stiffness << " N/m must be >= 0 (Poisson ratio <= 1/3)";
  } else if (!(p.boundary_bond_factor > 0.0 && p.boundary_bond_factor <= 1.0)) {
    msg << "boundary_bond_factor = " << p.boundary_bond_factor << " must be in (0, 1]";
  } else if (frames != mesh.nodes.size()) {
    msg << "bond network: " << frames << " node frames for " << mesh.nodes.size() << " nodes";
  } else {
    return;
  }
  throw Error(msg.str());
}

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// delta = G q for q = [u_i, w_i, u_j, w_j] (global): normal row and shear rows.
void bond_operators(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, Eigen::Matrix<double, 1, 12>& Gn,
                    Eigen::Matrix<double, 3, 12>& Gs) {
  const Eigen::Vector3d d = xj - xi;
  const double L = d.norm();
  const Eigen::Vector3d n = d / L;
  const double arm = 0.5 * L;  // contact point at the middle of the centre line
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  const Eigen::Matrix3d N = cross_matrix(n);  // -(w x n) = n x w = N w
  Gn.setZero();
  Gn.segment<3>(0) = -n.transpose();
  Gn.segment<3>(6) = n.transpose();
  Gs.block<3, 3>(0, 0) = -P;
  Gs.block<3, 3>(0, 3) = arm * N;
  Gs.block<3, 3>(0, 6) = P;
  Gs.block<3, 3>(0, 9) = arm * N;
}

}  // namespace

Eigen::SparseMatrix<double> bond_network_stiffness(const meshes::SurfaceMesh& mesh, const BondNetworkParameters& p,
                                                   const std::vector<Eigen::Matrix3d>& frames) {
  check(mesh, p, frames.size());
  // 6 x 6 blocks on the edge graph, assembled straight into compressed storage.
  linalg::BlockSparseBuilder K(meshes::node_adjacency(mesh), ball_dofs_per_node);
  Eigen::Matrix<double, 1, 12> Gn;
  Eigen::Matrix<double, 3, 12> Gs;
  for (const meshes::Edge& e : meshes::unique_edges(mesh)) {
    const int i = e.nodes[0], j = e.nodes[1];
    const double factor = e.on_boundary() ? p.boundary_bond_factor : 1.0;
    bond_operators(mesh.nodes[i], mesh.nodes[j], Gn, Gs);
    // Node frames: global q = T q_frame with T = diag(Q_i, Q_i, Q_j, Q_j).
    for (int k = 0; k < 2; ++k) {
      Gn.segment<3>(3 * k) = Gn.segment<3>(3 * k) * frames[i];
      Gn.segment<3>(6 + 3 * k) = Gn.segment<3>(6 + 3 * k) * frames[j];
      Gs.block<3, 3>(0, 3 * k) = Gs.block<3, 3>(0, 3 * k) * frames[i];
      Gs.block<3, 3>(0, 6 + 3 * k) = Gs.block<3, 3>(0, 6 + 3 * k) * frames[j];
    }
    const Matrix12 k = factor * (p.normal_stiffness * Gn.transpose() * Gn + p.shear_stiffness * Gs.transpose() * Gs);
    K.add(i, i, k.block<6, 6>(0, 0));
    K.add(j, i, k.block<6, 6>(6, 0));
    K.add(i, j, k.block<6, 6>(0, 6));
    K.add(j, j, k.block<6, 6>(6, 6));
  }
  return K.build();
}

double bond_network_energy(const meshes::SurfaceMesh& mesh, const BondNetworkParameters& p,
                           const std::vector<Eigen::Vector3d>& u, const std::vector<Eigen::Vector3d>& w) {
  double energy = 0.0;
  for (const meshes::Edge& e : meshes::unique_edges(mesh)) {
    const int i = e.nodes[0], j = e.nodes[1];
    const Eigen::Vector3d d = mesh.nodes[j] - mesh.nodes[i];
    const double L = d.norm();
    const Eigen::Vector3d n = d / L;
    const Eigen::Vector3d delta = (u[j] - u[i]) - (0.5 * L * (w[i] + w[j])).cross(n);
    const double dn = n.dot(delta);
    const Eigen::Vector3d ds = delta - dn * n;
    const double factor = e.on_boundary() ? p.boundary_bond_factor : 1.0;
    energy += factor * 0.5 * (p.normal_stiffness * dn * dn + p.shear_stiffness * ds.squaredNorm());  // Eq. 3
  }
  return energy;
}

Eigen::SparseMatrix<double> area_term_network_stiffness(const meshes::SurfaceMesh& mesh,
                                                        const std::vector<AreaTerm>& terms,
                                                        const std::vector<Eigen::Matrix3d>& frames) {
  if (frames.size() != mesh.nodes.size()) {
    std::ostringstream msg;
    msg << "area-term network: " << frames.size() << " node frames for " << mesh.nodes.size() << " nodes";
    throw Error(msg.str());
  }
  linalg::BlockSparseBuilder K(meshes::node_adjacency(mesh), ball_dofs_per_node);
  for (const AreaTerm& term : terms) {
    const TriangleStiffness k = area_term_triangle_stiffness(term, mesh.nodes);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        Eigen::Matrix<double, 6, 6> block = Eigen::Matrix<double, 6, 6>::Zero();
        block.topLeftCorner<3, 3>() =
            frames[term.nodes[a]].transpose() * k.block<3, 3>(3 * a, 3 * b) * frames[term.nodes[b]];
        K.add(term.nodes[a], term.nodes[b], block);
      }
    }
  }
  return K.build();
}

}  // namespace flexmem::dem
