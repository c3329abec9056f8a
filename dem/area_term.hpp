#pragma once
// The bonded-ball membrane with an area term (docs/area_term.md): per mesh triangle, its share
// of the pair-bond normal springs, a three-body energy from the change of its area, and (on a
// triangle that is not equilateral) a three-body coupling of its edge-length changes, chosen
// from the triangle's own geometry so that its strain energy is exactly the plane-stress CST's
// for any Poisson ratio in (-1, 0.5):
//   U_T = sum_k 1/2 w_k dL_k^2 + 1/2 sum_{k != l} c_kl dL_k dL_l + k_A (A - A0)^2 / (2 A0)
// with dL_k = L_k - L0_k the change of edge k (opposite node k) and A the triangle's area.
// The pair springs w (mu part, lambda = mu: what central springs give) are bonds of the DEM;
// the area term k_A = (lambda_2 - mu) t carries the rest of the bulk part, the coupling c_kl
// the part of mu that central springs cannot give on a non-equilateral triangle (zero on an
// equilateral one). Everything depends on edge lengths and area only: frame-indifferent, all
// forces lie in the triangle's plane and along its edges or area gradient, so linear and
// angular momentum are conserved; the ball rotations carry no membrane energy (no shear springs).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "dem/particles.hpp"

namespace flexmem::dem {

// `area_term = auto | on | off`: auto switches it on where the pair bonds alone cannot be
// the membrane: nu > 1/3 (Ks < 0 in Eq. 25) or a mesh that is not a regular hex lattice.
enum class AreaTermMode { automatic, on, off };
// Throws flexmem::Error naming `key` and the text unless it is auto, on or off.
AreaTermMode parse_area_term_mode(const std::string& text, const std::string& key);
std::string to_string(AreaTermMode mode);
// Whether the membrane gets the area term; throws flexmem::Error naming `key` for `off` with
// nu > 1/3 (no lattice of pair springs has it).
bool resolve_area_term(AreaTermMode mode, double poisson_ratio, bool regular_hex_lattice, const std::string& key);

// Plane-stress Lame constants of the membrane material, Pa (times t: N/m).
struct MembraneLame {
  double shear = 0.0;   // mu = E / (2 (1 + nu))
  double lambda = 0.0;  // lambda_2 = E nu / (1 - nu^2) (plane stress)
};
// Throws flexmem::Error unless E > 0, t > 0 and -1 < nu < 0.5 (the range of a rubber-like
// membrane the area term represents), naming the value.
MembraneLame membrane_lame(double youngs_modulus, double poisson_ratio, double thickness);

struct AreaTerm {
  std::array<int, 3> nodes{};                // node ids (membrane-local)
  std::array<double, 3> rest_length{};       // m, L0_k of edge k = (nodes[k+1], nodes[k+2])
  double rest_area = 0.0;                    // m^2, A0
  std::array<double, 3> edge_stiffness{};    // N/m, w_k: this triangle's share of bond k's normal spring
  double area_stiffness = 0.0;               // N/m, k_A (negative for nu < 1/3)
  std::array<double, 3> coupling{};          // N/m, c_12, c_20, c_01 (edge pairs), 0 on equilateral triangles
};

// Builds the terms of every triangle from its rest geometry (node positions `nodes`). Throws
// flexmem::Error naming the triangle and its area for a degenerate (zero-area) triangle, and
// for bad E, nu, t (membrane_lame).
std::vector<AreaTerm> make_area_terms(const std::vector<std::array<int, 3>>& triangles,
                                      const std::vector<Eigen::Vector3d>& nodes, double youngs_modulus,
                                      double poisson_ratio, double thickness);

// Per mesh edge (nodes[0] < nodes[1]) the summed share of its triangles: the bond normal
// stiffness, N/m. An edge on the boundary has one triangle and so half an interior bond.
struct EdgeSpring {
  std::array<int, 2> nodes{};
  double stiffness = 0.0;
};
std::vector<EdgeSpring> edge_springs(const std::vector<AreaTerm>& terms);

// Three-body energy (area term + coupling, the pair springs excluded: they are bonds), J, of
// node positions x[first + node].
double area_term_energy(const std::vector<AreaTerm>& terms, const std::vector<Eigen::Vector3d>& x, int first = 0);
// Adds -dE/dx of area_term_energy to force[first + node].
void add_area_term_forces(const std::vector<AreaTerm>& terms, const std::vector<Eigen::Vector3d>& x,
                          std::vector<Eigen::Vector3d>& force, int first = 0);

// Linear stiffness of one triangle about its rest state, 9 x 9 on [u_0, u_1, u_2] (global
// components): the pair springs' share, the coupling and the area term, i.e. the whole U_T.
using TriangleStiffness = Eigen::Matrix<double, 9, 9>;
TriangleStiffness area_term_triangle_stiffness(const AreaTerm& term, const std::vector<Eigen::Vector3d>& rest_nodes);

// Per node (membrane-local ids 0 .. node_count - 1), N/m: the stiffness the three-body part (area
// term and couplings, linearised about the rest state) adds to each translational dof in the form of
// the engine's critical time step, dt = sqrt(2 m / K) (dem/time_step.hpp): half the sum over the
// node's triangles of a bound of the triangle's stiffness norm (area_term.cpp). For the engine's
// estimate (ContributorStiffness of the area-term contributor) and a membrane ball's mass bound.
std::vector<double> area_term_node_stiffness(const std::vector<AreaTerm>& terms, int node_count);

}  // namespace flexmem::dem
