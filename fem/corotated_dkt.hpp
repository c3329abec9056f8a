#pragma once
// DKT plate bending (fem/dkt) for the explicit membrane, co-rotated: each triangle's current
// frame (fem/triangle_frame, through its three current nodes) carries the linear DKT of its
// reference shape. In that frame the nodes have no transverse displacement, so the bending
// strain is the nodal rotations relative to the frame,
//   theta_a = log(A R_a A0^T)    (A0, A: reference and current element axes, R_a: node rotation),
// its in-plane components (theta_x, theta_y) the DKT rotation dofs; the rotation about the
// element normal (drilling) has no stiffness and is left out, as in the static 5-dof shell.
// A rigid motion of nodes and rotations leaves every theta_a zero (objective), and for small
// strains the element is the linear DKT exactly: the frame's tilt by the nodal w is the rigid
// plane that the DKT stiffness leaves without energy.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace flexmem::fem {

// Reference data of one element, fixed at installation (kept small: every step streams it).
struct CorotatedDkt {
  Eigen::Quaterniond reference_inverse;            // A0^T (A0: reference axes, rows e1, e2, e3)
  Eigen::Matrix<double, 6, 6> rotation_stiffness;  // DKT block on (theta_x, theta_y) x 3 nodes, N m
};

using DktStiffness = Eigen::Matrix<double, 9, 9>;  // fem/dkt: (w, theta_x, theta_y) x 3 nodes

// From the whole reference DKT stiffness of the triangle (dkt_stiffness on its reference frame).
CorotatedDkt make_corotated_dkt(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1, const Eigen::Vector3d& X2,
                                const DktStiffness& stiffness);

// `rigidity`: bending_rigidity_matrix (fem/membrane_material.hpp). Throws for a degenerate triangle.
CorotatedDkt make_corotated_dkt(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1, const Eigen::Vector3d& X2,
                                const Eigen::Matrix3d& rigidity);

struct BendingResponse {
  double energy = 0.0;                    // J, theta^T K theta / 2
  std::array<Eigen::Vector3d, 3> force;   // N, internal nodal forces (along the current normal)
  std::array<Eigen::Vector3d, 3> moment;  // N m, internal nodal moments, global components
};

// Nodal rotations `rotation` (from the reference), positions `x`.
BendingResponse corotated_dkt_response(const CorotatedDkt& element, const std::array<Eigen::Vector3d, 3>& x,
                                       const std::array<Eigen::Quaterniond, 3>& rotation);

// Rotation vector of a unit quaternion (angle in [0, pi]).
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q);
// Unit quaternion of a rotation vector.
Eigen::Quaterniond rotation_quaternion(const Eigen::Vector3d& phi);

// Rotary inertia that one element gives each of its nodes, kg m^2: the physical m t^2 / 12 of its
// nodal mass m = rho t A / 3, raised where needed so that the element's rotations alone (its
// largest rotational stiffness over J) oscillate at most at omega_membrane / sqrt(2), omega_membrane
// = 2 / dt_membrane of the SVK estimate: the rotations then never set the step. The relaxed
// (static) answer does not depend on J.
double dkt_rotary_inertia(const CorotatedDkt& element, double nodal_mass, double thickness, double dt_membrane);

// Stable explicit step of the element's bending (2 / omega_max of its DKT stiffness over the lumped
// masses: `nodal_mass` on w, `rotary_inertia` on each rotation), s. The element eigenvalues bound
// the assembled one; the in-plane (SVK) and bending dofs of a flat element do not couple, so the
// membrane's step is the smaller of the two.
double dkt_critical_time_step(const DktStiffness& stiffness, double nodal_mass, double rotary_inertia);

}  // namespace flexmem::fem
