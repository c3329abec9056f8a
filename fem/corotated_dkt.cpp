#include "fem/corotated_dkt.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "fem/dkt.hpp"
#include "fem/triangle_frame.hpp"

namespace flexmem::fem {

Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q) {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;  // the same rotation, angle <= pi
  const Eigen::Vector3d v = sign * q.vec();
  const double s = v.norm(), w = sign * q.w();
  if (s < 1e-300) return 2.0 * v;
  return (2.0 * std::atan2(s, w) / s) * v;
}

Eigen::Quaterniond rotation_quaternion(const Eigen::Vector3d& phi) {
  const double h = 0.5 * phi.norm();
  const double sinc = h > 1e-4 ? std::sin(h) / h : 1.0 - h * h / 6.0;  // series: error < h^4 / 120
  const Eigen::Vector3d v = 0.5 * sinc * phi;
  return Eigen::Quaterniond(std::cos(h), v.x(), v.y(), v.z());
}

CorotatedDkt make_corotated_dkt(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1, const Eigen::Vector3d& X2,
                                const Eigen::Matrix3d& rigidity) {
  const TriangleFrame f = make_triangle_frame(X0, X1, X2);
  CorotatedDkt e;
  e.reference_axes = f.axes;
  e.stiffness = dkt_stiffness(f.xy, rigidity);
  constexpr int rot[6] = {1, 2, 4, 5, 7, 8};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) e.rotation_stiffness(i, j) = e.stiffness(rot[i], rot[j]);
  return e;
}

BendingResponse corotated_dkt_response(const CorotatedDkt& e, const std::array<Eigen::Vector3d, 3>& x,
                                       const std::array<Eigen::Quaterniond, 3>& rotation) {
  const TriangleFrame f = make_triangle_frame(x[0], x[1], x[2]);
  const Eigen::Matrix3d& A = f.axes;
  const Eigen::Matrix3d A0t = e.reference_axes.transpose();
  Eigen::Matrix<double, 6, 1> theta;
  for (int a = 0; a < 3; ++a) {
    // A R_a A0^T: the node's rotation as seen from the co-rotated element frame.
    const Eigen::Quaterniond relative(A * rotation[a].toRotationMatrix() * A0t);
    theta.segment<2>(2 * a) = rotation_vector(relative).head<2>();
  }
  const Eigen::Matrix<double, 6, 1> m = e.rotation_stiffness * theta;  // local nodal moments dE/dtheta
  BendingResponse r;
  r.energy = 0.5 * theta.dot(m);
  // dtheta_a = A dw_a (node spin dw_a) - dphi (frame rotation): moments -A^T m_a on the spins, and the
  // frame's tilt dphi = (dw/dy, -dw/dx) by the linear w of the nodes gives f_a = M_x N_a,y - M_y N_a,x.
  const Eigen::Vector2d M = m.segment<2>(0) + m.segment<2>(2) + m.segment<2>(4);
  const double twice_area = 2.0 * f.area;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector2d& pb = f.xy[(a + 1) % 3];
    const Eigen::Vector2d& pc = f.xy[(a + 2) % 3];
    const double dNdx = (pb.y() - pc.y()) / twice_area, dNdy = (pc.x() - pb.x()) / twice_area;
    r.force[a] = (M.x() * dNdy - M.y() * dNdx) * A.row(2).transpose();
    r.moment[a] = -(A.row(0).transpose() * m(2 * a) + A.row(1).transpose() * m(2 * a + 1));
  }
  return r;
}

double dkt_rotary_inertia(const CorotatedDkt& e, double nodal_mass, double thickness, double dt_membrane) {
  const double physical = nodal_mass * thickness * thickness / 12.0;
  const double k_max = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(e.rotation_stiffness, Eigen::EigenvaluesOnly)
                           .eigenvalues()
                           .maxCoeff();
  const double omega_membrane = 2.0 / dt_membrane;
  return std::max(physical, 2.0 * k_max / (omega_membrane * omega_membrane));
}

double dkt_critical_time_step(const CorotatedDkt& e, double nodal_mass, double rotary_inertia) {
  Eigen::Matrix<double, 9, 1> s;  // M^-1/2
  for (int a = 0; a < 3; ++a) {
    s(3 * a) = 1.0 / std::sqrt(nodal_mass);
    s(3 * a + 1) = s(3 * a + 2) = 1.0 / std::sqrt(rotary_inertia);
  }
  const Eigen::Matrix<double, 9, 9> scaled = s.asDiagonal() * e.stiffness * s.asDiagonal();
  const double lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>>(scaled, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  return 2.0 / std::sqrt(lambda);
}

}  // namespace flexmem::fem
