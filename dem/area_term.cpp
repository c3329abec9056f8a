#include "dem/area_term.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/validate_value.hpp"

namespace flexmem::dem {
namespace {

// Edge k joins nodes k+1 and k+2 (opposite node k).
constexpr int edge_from[3] = {1, 2, 0};
constexpr int edge_to[3] = {2, 0, 1};

// dA/dx of each node of triangle (a, b, c): 1/2 n x (opposite edge, counter-clockwise).
std::array<Eigen::Vector3d, 3> area_gradient(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                             const Eigen::Vector3d& c, double& area) {
  const Eigen::Vector3d N = (b - a).cross(c - a);
  const double norm = N.norm();
  area = 0.5 * norm;
  if (!(norm > 0.0)) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const Eigen::Vector3d n = N / norm;
  return {0.5 * n.cross(c - b), 0.5 * n.cross(a - c), 0.5 * n.cross(b - a)};
}

}  // namespace

AreaTermMode parse_area_term_mode(const std::string& text, const std::string& key) {
  if (text == "auto") return AreaTermMode::automatic;
  if (text == "on") return AreaTermMode::on;
  if (text == "off") return AreaTermMode::off;
  throw Error(key + " = '" + text + "' is not allowed; allowed: auto, on, off");
}

std::string to_string(AreaTermMode mode) {
  return mode == AreaTermMode::automatic ? "auto" : mode == AreaTermMode::on ? "on" : "off";
}

bool resolve_area_term(AreaTermMode mode, double nu, bool regular_hex_lattice, const std::string& key) {
  if (mode == AreaTermMode::on) return true;
  if (mode == AreaTermMode::automatic) return nu > 1.0 / 3.0 || !regular_hex_lattice;
  if (nu > 1.0 / 3.0)
    throw Error(key + " = off with poisson = " + value_text(nu) + ": the pair bonds alone need nu <= 1/3 (Eq. 25, Ks < 0 "
                "above); use " + key + " = auto or on");
  return false;
}

MembraneLame membrane_lame(double E, double nu, double t) {
  require_positive("membrane", "youngs", E, "Pa");
  require_positive("membrane", "thickness", t, "m");
  if (!std::isfinite(nu) || !(nu > -1.0 && nu < 0.5))
    reject("membrane", "poisson", nu, "", "in (-1, 0.5) for the ball membrane with an area term");
  return {E / (2.0 * (1.0 + nu)), E * nu / (1.0 - nu * nu)};
}

std::vector<AreaTerm> make_area_terms(const std::vector<std::array<int, 3>>& triangles,
                                      const std::vector<Eigen::Vector3d>& nodes, double E, double nu, double t) {
  const MembraneLame lame = membrane_lame(E, nu, t);
  const double mu = lame.shear;
  // Central springs can only give lambda = mu (Cauchy): their share of C in Voigt form.
  Eigen::Matrix3d C_springs;
  C_springs << 3.0 * mu, mu, 0.0, mu, 3.0 * mu, 0.0, 0.0, 0.0, mu;
  std::vector<AreaTerm> terms;
  terms.reserve(triangles.size());
  for (std::size_t n = 0; n < triangles.size(); ++n) {
    AreaTerm term;
    term.nodes = triangles[n];
    const Eigen::Vector3d& a = nodes.at(term.nodes[0]);
    const Eigen::Vector3d& b = nodes.at(term.nodes[1]);
    const Eigen::Vector3d& c = nodes.at(term.nodes[2]);
    double area = 0.0;
    area_gradient(a, b, c, area);
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if (!(area > 1e-10 * longest * longest)) {
      std::ostringstream msg;
      msg << "membrane area term: mesh triangle " << n << " (nodes " << term.nodes[0] << ", " << term.nodes[1] << ", "
          << term.nodes[2] << ") is degenerate: area " << area << " m^2 for a longest edge of " << longest
          << " m; it must be > 1e-10 x longest edge^2";
      throw Error(msg.str());
    }
    // In-plane frame and the edge strains e_k = t_k . eps . t_k = B_k . eps (Voigt, engineering shear).
    const Eigen::Vector3d e1 = (b - a).normalized();
    const Eigen::Vector3d e3 = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d e2 = e3.cross(e1);
    const std::array<const Eigen::Vector3d*, 3> x = {&a, &b, &c};
    Eigen::Matrix3d B;
    Eigen::Vector3d L;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = *x[edge_to[k]] - *x[edge_from[k]];
      L(k) = d.norm();
      const double tx = d.dot(e1) / L(k), ty = d.dot(e2) / L(k);
      B.row(k) << tx * tx, ty * ty, tx * ty;
      term.rest_length[k] = L(k);
    }
    term.rest_area = area;
    // U = 1/2 A0 t eps.C.eps with eps = B^-1 diag(1/L) dL: the springs' part as a 3 x 3 form in dL.
    const Eigen::Matrix3d S = L.cwiseInverse().asDiagonal();
    const Eigen::Matrix3d Binv = B.inverse();
    const Eigen::Matrix3d M = area * t * S * Binv.transpose() * C_springs * Binv * S;
    for (int k = 0; k < 3; ++k) term.edge_stiffness[k] = M(k, k);
    term.coupling = {M(1, 2), M(2, 0), M(0, 1)};
    // dA / A0 = tr(eps): k_A (A - A0)^2 / (2 A0) = 1/2 A0 (k_A) tr(eps)^2 adds lambda_2 - mu.
    term.area_stiffness = (lame.lambda - mu) * t;
    terms.push_back(term);
  }
  return terms;
}

std::vector<EdgeSpring> edge_springs(const std::vector<AreaTerm>& terms) {
  std::map<std::array<int, 2>, double> sum;
  for (const AreaTerm& term : terms) {
    for (int k = 0; k < 3; ++k) {
      const int i = term.nodes[edge_from[k]], j = term.nodes[edge_to[k]];
      sum[{std::min(i, j), std::max(i, j)}] += term.edge_stiffness[k];
    }
  }
  std::vector<EdgeSpring> out;
  out.reserve(sum.size());
  for (const auto& [nodes, k] : sum) out.push_back({nodes, k});
  return out;
}

namespace {

// Changes of the three edge lengths, their unit vectors (from -> to) and the area gradient.
struct TriangleState {
  Eigen::Vector3d dL;
  std::array<Eigen::Vector3d, 3> unit;
  std::array<Eigen::Vector3d, 3> dA;
  double area = 0.0;
};

TriangleState triangle_state(const AreaTerm& term, const std::vector<Eigen::Vector3d>& x, int first) {
  TriangleState s;
  const Eigen::Vector3d& a = x[first + term.nodes[0]];
  const Eigen::Vector3d& b = x[first + term.nodes[1]];
  const Eigen::Vector3d& c = x[first + term.nodes[2]];
  const std::array<const Eigen::Vector3d*, 3> p = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d d = *p[edge_to[k]] - *p[edge_from[k]];
    const double length = d.norm();
    s.dL(k) = length - term.rest_length[k];
    s.unit[k] = length > 0.0 ? Eigen::Vector3d(d / length) : Eigen::Vector3d::Zero();
  }
  s.dA = area_gradient(a, b, c, s.area);
  return s;
}

}  // namespace

double area_term_energy(const std::vector<AreaTerm>& terms, const std::vector<Eigen::Vector3d>& x, int first) {
  double energy = 0.0;
  for (const AreaTerm& term : terms) {
    const TriangleState s = triangle_state(term, x, first);
    const double dA = s.area - term.rest_area;
    energy += term.coupling[0] * s.dL(1) * s.dL(2) + term.coupling[1] * s.dL(2) * s.dL(0) +
              term.coupling[2] * s.dL(0) * s.dL(1) + 0.5 * term.area_stiffness * dA * dA / term.rest_area;
  }
  return energy;
}

void add_area_term_forces(const std::vector<AreaTerm>& terms, const std::vector<Eigen::Vector3d>& x,
                          std::vector<Eigen::Vector3d>& force, int first) {
  for (const AreaTerm& term : terms) {
    const TriangleState s = triangle_state(term, x, first);
    // dU/dL_k of the coupling: the three-body tension of edge k.
    const Eigen::Vector3d tension(term.coupling[2] * s.dL(1) + term.coupling[1] * s.dL(2),
                                  term.coupling[2] * s.dL(0) + term.coupling[0] * s.dL(2),
                                  term.coupling[1] * s.dL(0) + term.coupling[0] * s.dL(1));
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d f = tension(k) * s.unit[k];
      force[first + term.nodes[edge_from[k]]] += f;
      force[first + term.nodes[edge_to[k]]] -= f;
    }
    const double dUdA = term.area_stiffness * (s.area - term.rest_area) / term.rest_area;
    for (int k = 0; k < 3; ++k) force[first + term.nodes[k]] -= dUdA * s.dA[k];
  }
}

TriangleStiffness area_term_triangle_stiffness(const AreaTerm& term, const std::vector<Eigen::Vector3d>& rest_nodes) {
  const TriangleState s = triangle_state(term, rest_nodes, 0);
  Eigen::Matrix<double, 3, 9> G = Eigen::Matrix<double, 3, 9>::Zero();  // dL = G u
  Eigen::Matrix<double, 9, 1> g;                                        // dA = g . u
  for (int k = 0; k < 3; ++k) {
    G.block<1, 3>(k, 3 * edge_to[k]) = s.unit[k].transpose();
    G.block<1, 3>(k, 3 * edge_from[k]) = -s.unit[k].transpose();
    g.segment<3>(3 * k) = s.dA[k];
  }
  Eigen::Matrix3d M;
  M << term.edge_stiffness[0], term.coupling[2], term.coupling[1],  //
      term.coupling[2], term.edge_stiffness[1], term.coupling[0],   //
      term.coupling[1], term.coupling[0], term.edge_stiffness[2];
  return G.transpose() * M * G + (term.area_stiffness / term.rest_area) * g * g.transpose();
}

std::vector<double> area_term_node_stiffness(const std::vector<AreaTerm>& terms, int node_count) {
  std::vector<double> out(static_cast<std::size_t>(node_count), 0.0);
  for (const AreaTerm& term : terms) {
    // x.K.x = sum_T x_T.H_T.x_T <= sum_T |H_T| |x_T|^2, so node k adds at most sum_{T at k} |H_T| / m_k to
    // omega_max^2 = 2 K / m: K += |H_T| / 2 with |H_T| <= |k_A| |grad A|^2 / A0 + |c|_1 |G|^2, |grad A|^2 =
    // sum L_k^2 / 4 (|dA/dx_k| = L_k / 2), |G|^2 <= 4 (G: edge-length gradient, rows of two unit vectors).
    const double grad_area = 0.25 * (term.rest_length[0] * term.rest_length[0] + term.rest_length[1] * term.rest_length[1] +
                                     term.rest_length[2] * term.rest_length[2]);
    const double coupling = std::abs(term.coupling[0]) + std::abs(term.coupling[1]) + std::abs(term.coupling[2]);
    const double norm = std::abs(term.area_stiffness) * grad_area / term.rest_area + 4.0 * coupling;
    for (int node : term.nodes) {
      if (node < 0 || node >= node_count)
        throw Error("area term: node " + std::to_string(node) + " outside the membrane's " + std::to_string(node_count) + " nodes");
      out[static_cast<std::size_t>(node)] += 0.5 * norm;
    }
  }
  return out;
}

}  // namespace flexmem::dem
