// DKT bending in the explicit membrane (fem/corotated_dkt): bending off leaves the SVK forces
// bit for bit, a rigid rotation gives no bending force (objectivity), a plate bent to constant
// curvature kappa carries the plate moment D kappa, and undamped motion conserves energy.
#include <catch2/catch.hpp>

#include <cmath>

#include "fem/corotated_dkt.hpp"
#include "fem/explicit_membrane.hpp"
#include "fem/membrane_svk.hpp"
#include "tests/support/flat_meshes.hpp"

using namespace flexmem::fem;
using Eigen::Vector3d;

namespace {

ExplicitMembraneParams latex(bool bending) {
  ExplicitMembraneParams p;
  p.material = {1.25e6, 0.2, 3e-4};
  p.density = 1000.0;
  p.bending = bending;
  return p;
}

double plate_rigidity(const MembraneMaterial& m) {
  return m.youngs_modulus * std::pow(m.thickness, 3) / (12.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
}

// Deterministic numbers in [-1, 1].
double noise(int k) {
  const double s = std::sin(12.9898 * (k + 1) + 78.233) * 43758.5453;
  return 2.0 * (s - std::floor(s)) - 1.0;
}

}  // namespace

TEST_CASE("explicit bending: off, the nodal forces are the SVK element forces summed in element order, bit for bit",
          "[fem][bending]") {
  const auto mesh = flexmem::testing::flat_rectangle(0.02, 0.01, 6, 3);
  ExplicitMembrane m(mesh, latex(false));
  for (std::size_t k = 0; k < mesh.nodes.size(); ++k)
    m.positions()[k] += 1e-4 * Vector3d(noise(3 * k), noise(3 * k + 1), noise(3 * k + 2));
  const double energy = m.compute_forces();
  const Eigen::Matrix3d C = plane_stress_matrix(1.25e6, 0.2);
  std::vector<Vector3d> f(mesh.nodes.size(), Vector3d::Zero());
  double reference_energy = 0.0;
  for (const auto& t : mesh.triangles) {
    const SvkTriangle e = make_svk_triangle(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]]);
    const SvkResponse r = svk_response(e, C, 3e-4, {m.positions()[t[0]], m.positions()[t[1]], m.positions()[t[2]]});
    for (int a = 0; a < 3; ++a) f[t[a]] += r.force[a];
    reference_energy += r.energy;
  }
  for (std::size_t k = 0; k < f.size(); ++k) CHECK((m.force()[k].array() == f[k].array()).all());
  CHECK(energy == reference_energy);
  CHECK(m.rotations().empty());
  CHECK(m.rotary_inertias().empty());
}

TEST_CASE("explicit bending: a rigid rotation of a flat patch, nodes and rotations alike, gives no bending force",
          "[fem][bending]") {
  const auto mesh = flexmem::testing::flat_rectangle(0.01, 0.008, 4, 3);
  ExplicitMembrane m(mesh, latex(true));
  const Eigen::Quaterniond Q(Eigen::AngleAxisd(1.1, Vector3d(0.3, -0.5, 0.8).normalized()));
  const Vector3d shift(0.4, -0.2, 0.7);
  for (std::size_t k = 0; k < mesh.nodes.size(); ++k) {
    m.positions()[k] = Q * mesh.nodes[k] + shift;
    m.rotations()[k] = Q;
  }
  m.compute_forces();
  // Scale: the moment of a curvature 1 / L on this patch, D W / L ~ D; force D / L.
  const double D = plate_rigidity(latex(true).material);
  for (std::size_t k = 0; k < mesh.nodes.size(); ++k) CHECK(m.moments()[k].norm() < 1e-12 * D);
  // The bending forces alone (the SVK forces carry the round-off of the rotated positions).
  const Eigen::Matrix3d rigidity = bending_rigidity_matrix(latex(true).material);
  for (const auto& t : mesh.triangles) {
    const CorotatedDkt e = make_corotated_dkt(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]], rigidity);
    const BendingResponse r = corotated_dkt_response(e, {m.positions()[t[0]], m.positions()[t[1]], m.positions()[t[2]]},
                                                     {m.rotations()[t[0]], m.rotations()[t[1]], m.rotations()[t[2]]});
    CHECK(r.energy < 1e-24);
    for (int a = 0; a < 3; ++a) CHECK(r.force[a].norm() < 1e-12 * D / 0.01);
  }
}

TEST_CASE("explicit bending: a plate bent to constant curvature carries D kappa", "[fem][bending]") {
  // w = kappa x^2 / 2 with the nodes on that surface and each node turned to its tangent plane,
  // theta_y = -atan(kappa x) (w,x = -theta_y). The DKT represents this quadratic w exactly: energy
  // D kappa^2 / 2 per area (kappa_yy = kappa_xy = 0), interior nodes in equilibrium, and the nodes
  // of the edge x = L transmit the plate moment m_xx = D kappa over the width W (about e_y).
  const double L = 0.012, W = 0.008, kappa = 0.05;  // 1/m: kappa L = 6e-4, nonlinearity ~ (kappa L)^2
  const auto mesh = flexmem::testing::flat_rectangle(L, W, 6, 4);
  const MembraneMaterial mat = latex(true).material;
  const double D = plate_rigidity(mat);
  std::vector<Vector3d> x = mesh.nodes;
  std::vector<Eigen::Quaterniond> q(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k].z() = 0.5 * kappa * x[k].x() * x[k].x();
    q[k] = Eigen::Quaterniond(Eigen::AngleAxisd(-std::atan(kappa * mesh.nodes[k].x()), Vector3d::UnitY()));
  }
  const Eigen::Matrix3d rigidity = bending_rigidity_matrix(mat);
  std::vector<Vector3d> f(x.size(), Vector3d::Zero()), moment(x.size(), Vector3d::Zero());
  double energy = 0.0;
  for (const auto& t : mesh.triangles) {
    const CorotatedDkt e = make_corotated_dkt(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]], rigidity);
    const BendingResponse r = corotated_dkt_response(e, {x[t[0]], x[t[1]], x[t[2]]}, {q[t[0]], q[t[1]], q[t[2]]});
    energy += r.energy;
    for (int a = 0; a < 3; ++a) {
      f[t[a]] += r.force[a];
      moment[t[a]] += r.moment[a];
    }
  }
  CHECK(energy == Approx(0.5 * D * kappa * kappa * L * W).epsilon(1e-5));
  double edge = 0.0;  // moment about e_y through (L, 0, w(L)) of the edge nodes' internal loads
  const Vector3d pivot(L, 0.0, 0.5 * kappa * L * L);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const bool boundary = mesh.nodes[k].x() < 1e-12 || mesh.nodes[k].x() > L - 1e-12 || mesh.nodes[k].y() < 1e-12 ||
                          mesh.nodes[k].y() > W - 1e-12;
    if (!boundary) {
      CHECK(moment[k].norm() < 1e-4 * D * kappa * W);
      CHECK(f[k].norm() < 1e-4 * D * kappa * W / L);
    }
    if (mesh.nodes[k].x() > L - 1e-12) edge += (moment[k] + (x[k] - pivot).cross(f[k])).y();
  }
  // Internal loads oppose the applied edge moment +D kappa W (which turns the edge to -theta_y... i.e. bends it up).
  CHECK(std::abs(edge) == Approx(D * kappa * W).epsilon(1e-4));
}

TEST_CASE("explicit bending: undamped plate vibration conserves energy at fraction 0.25 of the step", "[fem][bending]") {
  // Cantilever patch: edge x = 0 clamped (nodes held, rotations held), the rest free, started
  // from small random transverse velocities and spins. Velocity Verlet conserves a shadow energy:
  // the total (kinetic + strain) oscillates by O((omega dt)^2) but does not drift.
  const auto mesh = flexmem::testing::flat_rectangle(0.02, 0.01, 8, 4);
  ExplicitMembrane m(mesh, latex(true));
  for (std::size_t k = 0; k < mesh.nodes.size(); ++k) {
    if (mesh.nodes[k].x() < 1e-12) {
      m.prescribe_velocity(static_cast<int>(k), Vector3d::Zero());
      m.hold_rotation(static_cast<int>(k));
      continue;
    }
    m.velocities()[k] = 1e-4 * Vector3d(0.0, 0.0, noise(3 * k));
    m.spins()[k] = 1e-2 * Vector3d(noise(3 * k + 1), noise(3 * k + 2), 0.0);
  }
  // Thin membrane (t / h = 0.12): the rotary inertia keeps bending from setting the step.
  CHECK(m.critical_time_step() == ExplicitMembrane(mesh, latex(false)).critical_time_step());
  const double dt = 0.25 * m.critical_time_step();
  double strain = m.compute_forces();
  const double e0 = m.kinetic_energy() + strain;
  const int steps = 4000, window = 400;
  double first = 0.0, last = 0.0, deviation = 0.0;
  for (int s = 0; s < steps; ++s) {
    m.begin_step(dt);
    strain = m.compute_forces();
    m.end_step(dt);
    const double e = m.kinetic_energy() + strain;
    deviation = std::max(deviation, std::abs(e - e0) / e0);
    if (s < window) first += e / window;
    if (s >= steps - window) last += e / window;
  }
  WARN("bending energy: largest deviation " << deviation << ", drift of the window means " << (last - first) / e0
                                            << " over " << steps << " steps, dt " << dt << " s");
  CHECK(deviation < 2e-2);
  CHECK(std::abs(last - first) / e0 < 1e-3);
}
