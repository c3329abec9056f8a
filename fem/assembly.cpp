#include "fem/assembly.hpp"

#include "fem/cst.hpp"
#include "fem/dkt.hpp"
#include "fem/triangle_frame.hpp"
#include "core/error.hpp"

namespace flexmem::fem {
namespace {

void check_frames(const meshes::SurfaceMesh& mesh, const NodeFrames& frames) {
  if (frames.size() != mesh.nodes.size()) throw Error("node frames: one frame per mesh node is required");
}

TriangleFrame frame_of(const meshes::SurfaceMesh& mesh, const std::array<int, 3>& t) {
  return make_triangle_frame(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]]);
}

}  // namespace

NodeFrames global_frames(int node_count) { return NodeFrames(node_count, Eigen::Matrix3d::Identity()); }

linalg::SparseMatrix assemble_membrane_stiffness(const meshes::SurfaceMesh& mesh, const MembraneMaterial& material,
                                         const NodeFrames& frames) {
  validate(material);
  check_frames(mesh, frames);
  const Eigen::Matrix3d C = plane_stress_matrix(material.youngs_modulus, material.poisson_ratio);
  linalg::BlockSparseBuilder builder(meshes::node_adjacency(mesh), membrane_dofs_per_node);
  for (const auto& t : mesh.triangles) {
    const TriangleFrame f = frame_of(mesh, t);
    const Eigen::Matrix<double, 6, 6> k = cst_stiffness(f, C, material.thickness);
    // Node a's in-plane local dofs from its frame dofs: [e1; e2] Q_a.
    Eigen::Matrix<double, 2, 3> T[3];
    for (int a = 0; a < 3; ++a) T[a] = f.axes.topRows<2>() * frames[t[a]];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        builder.add(t[a], t[b], T[a].transpose() * k.block<2, 2>(2 * a, 2 * b) * T[b]);
  }
  return builder.build();
}

linalg::SparseMatrix assemble_shell_stiffness(const meshes::SurfaceMesh& mesh, const MembraneMaterial& material,
                                      const NodeFrames& frames) {
  validate(material);
  check_frames(mesh, frames);
  const Eigen::Matrix3d C = plane_stress_matrix(material.youngs_modulus, material.poisson_ratio);
  const Eigen::Matrix3d D = bending_rigidity_matrix(material);
  linalg::BlockSparseBuilder builder(meshes::node_adjacency(mesh), shell_dofs_per_node);
  for (const auto& t : mesh.triangles) {
    const TriangleFrame f = frame_of(mesh, t);
    const Eigen::Matrix<double, 6, 6> km = cst_stiffness(f, C, material.thickness);
    const Eigen::Matrix<double, 9, 9> kb = dkt_stiffness(f.xy, D);
    // Element-local dofs per node: (u, v, w, theta_x, theta_y) = T_a (u_1, u_2, u_3, phi_2, phi_3).
    Eigen::Matrix<double, 5, 5> T[3];
    for (int a = 0; a < 3; ++a) {
      T[a].setZero();
      T[a].topLeftCorner<3, 3>() = f.axes * frames[t[a]];
      T[a].bottomRightCorner<2, 2>() = f.axes.topRows<2>() * frames[t[a]].rightCols<2>();
    }
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        Eigen::Matrix<double, 5, 5> k = Eigen::Matrix<double, 5, 5>::Zero();
        k.topLeftCorner<2, 2>() = km.block<2, 2>(2 * a, 2 * b);
        k.bottomRightCorner<3, 3>() = kb.block<3, 3>(3 * a, 3 * b);
        builder.add(t[a], t[b], T[a].transpose() * k * T[b]);
      }
    }
  }
  return builder.build();
}

double membrane_strain_energy(const meshes::SurfaceMesh& mesh, const MembraneMaterial& material,
                              const std::vector<Eigen::Vector3d>& u) {
  const Eigen::Matrix3d C = plane_stress_matrix(material.youngs_modulus, material.poisson_ratio);
  double energy = 0.0;
  for (const auto& t : mesh.triangles) {
    const TriangleFrame f = frame_of(mesh, t);
    const Eigen::Vector3d eps = cst_strain(f, {u[t[0]], u[t[1]], u[t[2]]});
    energy += 0.5 * eps.dot(C * eps) * f.area * material.thickness;
  }
  return energy;
}

}  // namespace flexmem::fem
