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
  const double s2 = v.squaredNorm(), w = sign * q.w();
  // angle / sin(angle / 2) = 2 atan(t) / s, t = s / w; for t < 0.01 its series to t^6 (error < t^8 / 9,
  // below round-off) spares the atan2 of the small rotations that bending strains are.
  const double t2 = s2 / (w * w);
  if (t2 < 1e-4) return (2.0 / w) * (1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 / 7.0))) * v;
  const double s = std::sqrt(s2);
  return (2.0 * std::atan2(s, w) / s) * v;
}

Eigen::Quaterniond rotation_quaternion(const Eigen::Vector3d& phi) {
  const double h2 = 0.25 * phi.squaredNorm();  // (angle / 2)^2
  if (h2 < 1e-8) {  // series: errors below h^6 / 720 < 1e-27 (one step's spin is tiny)
    const Eigen::Vector3d v = 0.5 * (1.0 - h2 / 6.0) * phi;
    return Eigen::Quaterniond(1.0 - 0.5 * h2 * (1.0 - h2 / 12.0), v.x(), v.y(), v.z());
  }
  const double h = std::sqrt(h2);
  const Eigen::Vector3d v = (0.5 * std::sin(h) / h) * phi;
  return Eigen::Quaterniond(std::cos(h), v.x(), v.y(), v.z());
}

CorotatedDkt make_corotated_dkt(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1, const Eigen::Vector3d& X2,
                                const DktStiffness& stiffness) {
  const TriangleFrame f = make_triangle_frame(X0, X1, X2);
  CorotatedDkt e;
  e.reference_inverse = Eigen::Quaterniond(Eigen::Matrix3d(f.axes.transpose()));
  constexpr int rot[6] = {1, 2, 4, 5, 7, 8};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) e.rotation_stiffness(i, j) = stiffness(rot[i], rot[j]);
  return e;
}

CorotatedDkt make_corotated_dkt(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1, const Eigen::Vector3d& X2,
                                const Eigen::Matrix3d& rigidity) {
  return make_corotated_dkt(X0, X1, X2, dkt_stiffness(make_triangle_frame(X0, X1, X2).xy, rigidity));
}

BendingResponse corotated_dkt_response(const CorotatedDkt& e, const std::array<Eigen::Vector3d, 3>& x,
                                       const std::array<Eigen::Quaterniond, 3>& rotation) {
  const TriangleFrame f = make_triangle_frame(x[0], x[1], x[2]);
  const Eigen::Matrix3d& A = f.axes;
  const Eigen::Quaterniond frame(A);  // one matrix-to-quaternion conversion per element
  Eigen::Matrix<double, 6, 1> theta;
  for (int a = 0; a < 3; ++a) {
    // A R_a A0^T: the node's rotation as seen from the co-rotated element frame.
    const Eigen::Quaterniond relative = frame * rotation[a] * e.reference_inverse;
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

double dkt_critical_time_step(const DktStiffness& stiffness, double nodal_mass, double rotary_inertia) {
  Eigen::Matrix<double, 9, 1> s;  // M^-1/2
  for (int a = 0; a < 3; ++a) {
    s(3 * a) = 1.0 / std::sqrt(nodal_mass);
    s(3 * a + 1) = s(3 * a + 2) = 1.0 / std::sqrt(rotary_inertia);
  }
  const Eigen::Matrix<double, 9, 9> scaled = s.asDiagonal() * stiffness * s.asDiagonal();
  const double lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>>(scaled, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  return 2.0 / std::sqrt(lambda);
}

}  // namespace flexmem::fem
