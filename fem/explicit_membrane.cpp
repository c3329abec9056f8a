#include "fem/explicit_membrane.hpp"

#include <Eigen/Geometry>
#include <omp.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/validate_value.hpp"
#include "fem/dkt.hpp"
#include "fem/triangle_frame.hpp"

namespace flexmem::fem {

void validate(const ExplicitMembraneParams& p) {
  validate(p.material);
  require_positive("FEM membrane", "density", p.density, "kg/m^3");
  if (!std::isfinite(p.mass_scaling) || !(p.mass_scaling >= 1.0)) reject("FEM membrane", "mass_scaling", p.mass_scaling, "", "finite and >= 1");
  require_non_negative("FEM membrane", "damping_rate", p.damping_rate, "1/s");
  require_ratio("FEM membrane", "local_damping", p.local_damping);
  if (p.threads < 0) reject("FEM membrane", "threads", p.threads, "", ">= 0 (0: OpenMP default)");
}

ExplicitMembrane::ExplicitMembrane(const meshes::SurfaceMesh& mesh, const ExplicitMembraneParams& params)
    : params_(params),
      elasticity_(plane_stress_matrix(params.material.youngs_modulus, params.material.poisson_ratio)),
      triangles_(mesh.triangles),
      x_(mesh.nodes) {
  validate(params);
  meshes::check_mesh(mesh, "FEM membrane");
  const std::size_t n = x_.size();
  v_.assign(n, Eigen::Vector3d::Zero());
  f_.assign(n, Eigen::Vector3d::Zero());
  external_.assign(n, Eigen::Vector3d::Zero());
  prescribed_.assign(n, Eigen::Vector3d::Zero());
  is_prescribed_.assign(n, {false, false, false});
  m_.assign(n, 0.0);
  elements_.reserve(triangles_.size());
  for (const auto& t : triangles_) {
    elements_.push_back(make_svk_triangle(x_[t[0]], x_[t[1]], x_[t[2]]));
    reference_normal_.push_back((x_[t[1]] - x_[t[0]]).cross(x_[t[2]] - x_[t[0]]).normalized());
    const double nodal = params.density * params.material.thickness * elements_.back().reference_area / 3.0;
    for (int v : t) m_[v] += params.mass_scaling * nodal;
  }
  node_row_.assign(n + 1, 0);
  for (const auto& t : triangles_)
    for (int v : t) ++node_row_[v + 1];
  for (std::size_t i = 0; i < n; ++i) node_row_[i + 1] += node_row_[i];
  node_entry_.resize(node_row_[n]);
  std::vector<int> fill(node_row_.begin(), node_row_.end() - 1);
  for (std::size_t e = 0; e < triangles_.size(); ++e)
    for (int k = 0; k < 3; ++k) node_entry_[fill[triangles_[e][k]]++] = static_cast<int>(3 * e + k);
  element_force_.resize(triangles_.size());
  element_energy_.resize(triangles_.size());
  if (params.bending) {
    const Eigen::Matrix3d D = bending_rigidity_matrix(params.material);
    const double E = params.material.youngs_modulus, nu = params.material.poisson_ratio, t = params.material.thickness;
    j_.assign(n, 0.0);
    bending_.reserve(triangles_.size());
    for (std::size_t e = 0; e < triangles_.size(); ++e) {
      const std::array<Eigen::Vector3d, 3> X{x_[triangles_[e][0]], x_[triangles_[e][1]], x_[triangles_[e][2]]};
      const DktStiffness K = dkt_stiffness(make_triangle_frame(X[0], X[1], X[2]).xy, D);
      bending_.push_back(make_corotated_dkt(X[0], X[1], X[2], K));
      const double nodal = params.density * t * elements_[e].reference_area / 3.0;
      const double inertia = dkt_rotary_inertia(bending_.back(), nodal, t, svk_critical_time_step(X, E, nu, params.density));
      bending_step_.push_back(dkt_critical_time_step(K, nodal, inertia));
      for (int v : triangles_[e]) j_[v] += params.mass_scaling * inertia;
    }
    q_.assign(n, Eigen::Quaterniond::Identity());
    w_.assign(n, Eigen::Vector3d::Zero());
    mom_.assign(n, Eigen::Vector3d::Zero());
    external_moment_.assign(n, Eigen::Vector3d::Zero());
    rotation_held_.assign(n, 0);
    element_moment_.resize(triangles_.size());
  }
}

// Small meshes run serially: forking threads costs more than it saves (results are the same).
int ExplicitMembrane::working_threads() const {
  if (triangles_.size() < 2048) return 1;
  return params_.threads > 0 ? params_.threads : std::max(1, omp_get_max_threads());
}

void ExplicitMembrane::prescribe_velocity(int node, const Eigen::Vector3d& velocity, const std::array<bool, 3>& axes) {
  is_prescribed_.at(node) = axes;
  prescribed_[node] = velocity;
  for (int a = 0; a < 3; ++a)
    if (axes[a]) v_[node][a] = velocity[a];
}

void ExplicitMembrane::release(int node) { is_prescribed_.at(node) = {false, false, false}; }

void ExplicitMembrane::hold_rotation(int node, bool held) {
  if (!params_.bending) throw Error("FEM membrane: hold_rotation needs bending (the nodes have no rotations without it)");
  rotation_held_.at(node) = held ? 1 : 0;
  if (held) w_[node].setZero();
}

ExplicitMembraneState ExplicitMembrane::state() const {
  return {x_, v_, f_, prescribed_, is_prescribed_, q_, w_, mom_, rotation_held_};
}

void ExplicitMembrane::set_state(const ExplicitMembraneState& s) {
  const std::size_t n = x_.size();
  if (s.position.size() != n || s.velocity.size() != n || s.force.size() != n || s.prescribed_velocity.size() != n ||
      s.prescribed.size() != n) {
    std::ostringstream msg;
    msg << "FEM membrane state has " << s.position.size() << " nodes, the mesh " << n;
    throw Error(msg.str());
  }
  const std::size_t r = params_.bending ? n : 0;
  if (s.rotation.size() != r || s.spin.size() != r || s.moment.size() != r || s.rotation_held.size() != r) {
    std::ostringstream msg;
    msg << "FEM membrane state has " << s.rotation.size() << " nodal rotations, the membrane (bending "
        << (params_.bending ? "on" : "off") << ") " << r;
    throw Error(msg.str());
  }
  x_ = s.position;
  v_ = s.velocity;
  f_ = s.force;
  prescribed_ = s.prescribed_velocity;
  is_prescribed_ = s.prescribed;
  q_ = s.rotation;
  w_ = s.spin;
  mom_ = s.moment;
  rotation_held_ = s.rotation_held;
}

void ExplicitMembrane::begin_step(double dt) {
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (m_[i] > 0.0) v_[i] += 0.5 * dt * (f_[i] - params_.damping_rate * m_[i] * v_[i]) / m_[i];
    for (int a = 0; a < 3; ++a)
      if (is_prescribed_[i][a]) v_[i][a] = prescribed_[i][a];
    x_[i] += dt * v_[i];
    external_[i].setZero();
  }
  // Rotations: the same half kick of the spins (spherical rotary inertia, so no gyroscopic term),
  // then R <- exp(dt [w]) R.
  for (std::size_t i = 0; i < q_.size(); ++i) {
    if (rotation_held_[i]) w_[i].setZero();
    else if (j_[i] > 0.0) w_[i] += 0.5 * dt * (mom_[i] - params_.damping_rate * j_[i] * w_[i]) / j_[i];
    q_[i] = (rotation_quaternion(dt * w_[i]) * q_[i]).normalized();
    external_moment_[i].setZero();
  }
}

double ExplicitMembrane::compute_forces() {
  const int ne = static_cast<int>(elements_.size());
  const int n = static_cast<int>(x_.size());
  const double alpha = params_.local_damping;
  const int nt = working_threads();
  // Local damping of node i's net force f (moment likewise): oppose the motion.
  auto damp = [alpha](Eigen::Vector3d& f, const Eigen::Vector3d& v) {
    if (alpha > 0.0)
      for (int a = 0; a < 3; ++a)
        if (v[a] != 0.0) f[a] -= std::copysign(alpha * std::abs(f[a]), v[a]);
  };
  if (nt == 1) {
    // One thread: each element's forces go straight to its nodes, in element order, the order in
    // which the threads' gather below sums them: the same sums without the scratch arrays.
    for (int i = 0; i < n; ++i) f_[i].setZero();
    if (params_.bending)
      for (int i = 0; i < n; ++i) mom_[i].setZero();
    double energy = 0.0;
    for (int e = 0; e < ne; ++e) {
      const auto& t = triangles_[e];
      const SvkResponse r = membrane_response(params_.law, elements_[e], elasticity_, params_.material.thickness, {x_[t[0]], x_[t[1]], x_[t[2]]});
      double element_energy = r.energy;
      if (params_.bending) {
        const BendingResponse b = corotated_dkt_response(bending_[e], {x_[t[0]], x_[t[1]], x_[t[2]]}, {q_[t[0]], q_[t[1]], q_[t[2]]});
        for (int k = 0; k < 3; ++k) {
          f_[t[k]] += r.force[k] + b.force[k];
          mom_[t[k]] += b.moment[k];
        }
        element_energy += b.energy;
      } else {
        for (int k = 0; k < 3; ++k) f_[t[k]] += r.force[k];
      }
      energy += element_energy;  // element order
    }
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d f = f_[i] + external_[i];
      damp(f, v_[i]);
      f_[i] = f;
      if (params_.bending) {
        Eigen::Vector3d m = mom_[i] + external_moment_[i];
        damp(m, w_[i]);
        mom_[i] = m;
      }
    }
    return energy;
  }
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
#pragma omp for schedule(static)
    for (int e = 0; e < ne; ++e) {
      const auto& t = triangles_[e];
      const SvkResponse r = membrane_response(params_.law, elements_[e], elasticity_, params_.material.thickness, {x_[t[0]], x_[t[1]], x_[t[2]]});
      element_force_[e] = r.force;
      element_energy_[e] = r.energy;
      if (params_.bending) {
        const BendingResponse b = corotated_dkt_response(bending_[e], {x_[t[0]], x_[t[1]], x_[t[2]]}, {q_[t[0]], q_[t[1]], q_[t[2]]});
        for (int k = 0; k < 3; ++k) element_force_[e][k] += b.force[k];
        element_moment_[e] = b.moment;
        element_energy_[e] += b.energy;
      }
    }
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero();
      for (int q = node_row_[i]; q < node_row_[i + 1]; ++q) f += element_force_[node_entry_[q] / 3][node_entry_[q] % 3];
      f += external_[i];
      damp(f, v_[i]);
      f_[i] = f;
      if (params_.bending) {
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        for (int q = node_row_[i]; q < node_row_[i + 1]; ++q) m += element_moment_[node_entry_[q] / 3][node_entry_[q] % 3];
        m += external_moment_[i];
        damp(m, w_[i]);
        mom_[i] = m;
      }
    }
  }
  double energy = 0.0;
  for (int e = 0; e < ne; ++e) energy += element_energy_[e];  // element order
  return energy;
}

void ExplicitMembrane::end_step(double dt) {
  // Damping on the half-step velocity keeps the kick explicit: v += dt/2 (f - alpha m v)/m.
  const double a = 0.5 * dt * params_.damping_rate;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (m_[i] <= 0.0) continue;
    v_[i] = (v_[i] + 0.5 * dt * f_[i] / m_[i]) / (1.0 + a);
    for (int k = 0; k < 3; ++k)
      if (is_prescribed_[i][k]) v_[i][k] = prescribed_[i][k];
  }
  for (std::size_t i = 0; i < q_.size(); ++i) {
    if (rotation_held_[i]) w_[i].setZero();
    else if (j_[i] > 0.0) w_[i] = (w_[i] + 0.5 * dt * mom_[i] / j_[i]) / (1.0 + a);
  }
}

double ExplicitMembrane::critical_time_step() const {
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& t : triangles_) {
    dt = std::min(dt, svk_critical_time_step({x_[t[0]], x_[t[1]], x_[t[2]]}, params_.material.youngs_modulus,
                                             params_.material.poisson_ratio, params_.density));
  }
  for (double b : bending_step_) dt = std::min(dt, b);  // reference shape: the DKT stiffness is the reference one
  return dt * std::sqrt(params_.mass_scaling);
}

double ExplicitMembrane::kinetic_energy() const {
  double k = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) k += 0.5 * m_[i] * v_[i].squaredNorm();
  for (std::size_t i = 0; i < q_.size(); ++i) k += 0.5 * j_[i] * w_[i].squaredNorm();
  return k;
}

void ExplicitMembrane::check_elements(std::int64_t step) const {
  for (std::size_t e = 0; e < triangles_.size(); ++e) {
    const auto& t = triangles_[e];
    const Eigen::Vector3d area2 = (x_[t[1]] - x_[t[0]]).cross(x_[t[2]] - x_[t[0]]);
    const double ratio = 0.5 * area2.norm() / elements_[e].reference_area;
    if (!std::isfinite(ratio) || ratio <= 1e-6) {
      std::ostringstream msg;
      msg << "FEM membrane element " << e << " (nodes " << t[0] << ", " << t[1] << ", " << t[2]
          << ") has collapsed or inverted at step " << step << " (current / reference area " << ratio << ")";
      throw Error(msg.str());
    }
  }
}

int ExplicitMembrane::folded_elements() const {
  int folded = 0;
  for (std::size_t e = 0; e < triangles_.size(); ++e) {
    const auto& t = triangles_[e];
    if ((x_[t[1]] - x_[t[0]]).cross(x_[t[2]] - x_[t[0]]).dot(reference_normal_[e]) < 0.0) ++folded;
  }
  return folded;
}

}  // namespace flexmem::fem
