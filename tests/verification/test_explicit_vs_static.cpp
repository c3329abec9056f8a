// The explicit dynamic FEM membrane, relaxed with damping under the verification loads,
// converges to the static CHOLMOD answer on the same mesh (an independent solver of the
// linear problem), and to the closed-form large-deformation inflation of an open cylinder.
#include <catch2/catch.hpp>

#include <cmath>

#include "meshes/cylinder_geometry.hpp"
#include "verification/load_cases.hpp"
#include "dem/membrane_pressure.hpp"
#include "fem/explicit_membrane.hpp"

using namespace flexmem;
using Eigen::Vector3d;

namespace {

verification::VerificationCase small_case(verification::VerificationLoad load) {
  verification::VerificationCase c;
  c.load = load;
  c.model = verification::MembraneModel::fem;
  c.cylinder.ratio = 10.0;
  c.force = 0.01;     // N: axial strain 1.7e-4, so SVK's nonlinearity (~1.5 eps) stays < 0.03 %
  c.pressure = 10.0;  // Pa: hoop strain 6.7e-4
  return c;
}

fem::ExplicitMembrane relaxing_membrane(const verification::VerificationCase& c, const meshes::SurfaceMesh& mesh) {
  fem::ExplicitMembraneParams p;
  p.material = {c.youngs, c.poisson, c.thickness};
  p.density = 1000.0;
  p.damping_rate = 1200.0;  // about critical for the slowest (axial) mode, pi c / 2H ~ 580 rad/s
  return fem::ExplicitMembrane(mesh, p);
}

// Holds node 0 of the bottom ring (at theta = 0, so y is its tangential direction) against
// rotation about the axis; a membrane's rigid-body and inextensional modes carry no load here.
int hold_rotation(fem::ExplicitMembrane& m, const meshes::CylinderGeometry& g, bool hold_axially) {
  int anchor = g.bottom_ring.front();
  for (int v : g.bottom_ring)
    if (m.positions()[v].x() > m.positions()[anchor].x()) anchor = v;
  m.prescribe_velocity(anchor, Vector3d::Zero(), {false, true, hold_axially});
  return anchor;
}

}  // namespace

TEST_CASE("explicit membrane: relaxed tension equals the static CHOLMOD elongation", "[coupling][explicit]") {
  const auto c = small_case(verification::VerificationLoad::tension);
  const verification::VerificationResult reference = verification::run_verification(c);
  const auto g = meshes::measure_cylinder(reference.mesh, "test mesh");
  fem::ExplicitMembrane m = relaxing_membrane(c, reference.mesh);
  for (int v : g.bottom_ring) m.prescribe_velocity(v, Vector3d::Zero(), {false, false, true});
  hold_rotation(m, g, true);
  const double dt = 0.5 * m.critical_time_step();
  for (int step = 0; step < 4000; ++step) {
    m.begin_step(dt);
    for (int v : g.top_ring) m.external_force()[v].z() += c.force / static_cast<double>(g.top_ring.size());
    m.compute_forces();
    m.end_step(dt);
  }
  double top = 0.0;
  for (int v : g.top_ring) top += (m.positions()[v] - reference.mesh.nodes[v]).z() / g.top_ring.size();
  CHECK(top == Approx(reference.numeric).epsilon(5e-3));
}

TEST_CASE("explicit membrane: relaxed follower pressure equals the static CHOLMOD radial displacement", "[coupling][explicit]") {
  const auto c = small_case(verification::VerificationLoad::pressure);
  const verification::VerificationResult reference = verification::run_verification(c);
  const auto g = meshes::measure_cylinder(reference.mesh, "test mesh");
  fem::ExplicitMembrane m = relaxing_membrane(c, reference.mesh);
  hold_rotation(m, g, true);  // the only axial restraint: free ends
  const double dt = 0.5 * m.critical_time_step();
  for (int step = 0; step < 4000; ++step) {
    m.begin_step(dt);
    // Internal pressure: Eq. 27 with sigma = -p on outward-oriented triangles, from current positions.
    const auto f = dem::membrane_pressure_forces(m.triangles(), m.positions(), -c.pressure);
    for (std::size_t k = 0; k < f.size(); ++k) m.external_force()[k] += f[k];
    m.compute_forces();
    m.end_step(dt);
  }
  std::vector<Vector3d> u(m.positions().size());
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = m.positions()[k] - reference.mesh.nodes[k];
  const meshes::RingProfile profile = meshes::ring_profile(reference.mesh, g, u);
  const double mid = g.bottom_z + 0.5 * g.height;
  std::size_t nearest = 0;
  for (std::size_t k = 0; k < profile.z.size(); ++k)
    if (std::abs(profile.z[k] - mid) < std::abs(profile.z[nearest] - mid)) nearest = k;
  CHECK(profile.u_r[nearest] == Approx(reference.numeric).epsilon(5e-3));
}

TEST_CASE("explicit membrane: open cylinder inflated to 20 % hoop strain follows the SVK closed form",
          "[coupling][explicit]") {
  // Long open cylinder (free ends, no axial load), follower pressure p. With stretches lambda
  // (hoop) and lambda_z: S_z = 0 gives lambda_z^2 = 1 - nu (lambda^2 - 1), then S_theta = E E_theta
  // with E_theta = (lambda^2 - 1) / 2, and hoop equilibrium per current length t S_theta = p R lambda_z.
  auto c = small_case(verification::VerificationLoad::pressure);
  c.cylinder.ratio = 30.0;  // 94 nodes per ring: polygon faceting (pi/N)^2 / 2 = 0.06 %
  c.cylinder.height = 0.02;
  const double lambda = 1.2;
  const double lambda_z = std::sqrt(1.0 - c.poisson * (lambda * lambda - 1.0));
  const double R = c.cylinder.radius;
  const double pressure = c.thickness * c.youngs * 0.5 * (lambda * lambda - 1.0) / (R * lambda_z);
  const verification::VerificationResult geometry_only = verification::run_verification(c);  // the same hex mesh
  const auto& mesh = geometry_only.mesh;
  const auto g = meshes::measure_cylinder(mesh, "test mesh");
  fem::ExplicitMembrane m = relaxing_membrane(c, mesh);
  hold_rotation(m, g, true);
  const double dt = 0.5 * m.critical_time_step();
  const int steps = 6000, ramp = 3000;
  for (int step = 0; step < steps; ++step) {
    m.begin_step(dt);
    const double p = pressure * std::min(1.0, (step + 1.0) / ramp);  // ramp: no overshoot
    const auto f = dem::membrane_pressure_forces(m.triangles(), m.positions(), -p);
    for (std::size_t k = 0; k < f.size(); ++k) m.external_force()[k] += f[k];
    m.compute_forces();
    m.end_step(dt);
  }
  double radius = 0.0;
  for (const auto& x : m.positions()) radius += std::hypot(x.x(), x.y()) / m.positions().size();
  CHECK(radius / g.node_radius == Approx(lambda).epsilon(2e-3));
  double height = 0.0;
  for (int v : g.top_ring) height += m.positions()[v].z() / g.top_ring.size();
  for (int v : g.bottom_ring) height -= m.positions()[v].z() / g.bottom_ring.size();
  CHECK(height / g.height == Approx(lambda_z).epsilon(2e-3));
}

TEST_CASE("explicit membrane with bending: relaxed clamped cylinder under pressure equals the static CST + DKT shell",
          "[coupling][explicit][bending]") {
  // Both end rings clamped (translations and rotations), internal follower pressure. The static
  // shell (CHOLMOD, 5 dofs per node) on the same hex mesh is the independent answer; it is checked
  // against the thin-shell closed form in test_load_cases. p = 1 Pa keeps the hoop strain at 7e-5,
  // so SVK's geometric nonlinearity and the follower load stay < 1e-4 of the answer.
  verification::VerificationCase c;
  c.load = verification::VerificationLoad::clamped_pressure;
  c.model = verification::MembraneModel::shell;
#ifdef FLEXMEM_SANITIZED_BUILD
  c.cylinder.ratio = 12.0;
#else
  c.cylinder.ratio = 20.0;  // node spacing 2.5 mm against the layer length 1 / beta = 2.1 mm
#endif
  c.cylinder.height = 0.03;  // long against 1 / beta: the two boundary layers do not meet
  c.pressure = 1.0;
  const verification::VerificationResult reference = verification::run_verification(c);
  const auto g = meshes::measure_cylinder(reference.mesh, "test mesh");
  fem::ExplicitMembraneParams p;
  p.material = {c.youngs, c.poisson, c.thickness};
  p.density = 1000.0;
  p.bending = true;
  p.damping_rate = 2000.0;  // decay rate alpha / 2 for every mode above omega = alpha / 2 (hoop: c / R ~ 1400 rad/s)
  fem::ExplicitMembrane m(reference.mesh, p);
  for (const auto* ring : {&g.bottom_ring, &g.top_ring})
    for (int v : *ring) {
      m.prescribe_velocity(v, Vector3d::Zero());
      m.hold_rotation(v);
    }
  const double dt = 0.5 * m.critical_time_step();
  auto profile = [&] {
    std::vector<Vector3d> u(m.positions().size());
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = m.positions()[k] - reference.mesh.nodes[k];
    return meshes::ring_profile(reference.mesh, g, u);
  };
  const int steps = 3000;
  for (int step = 0; step < steps; ++step) {
    m.begin_step(dt);
    const auto f = dem::membrane_pressure_forces(m.triangles(), m.positions(), -c.pressure);
    for (std::size_t k = 0; k < f.size(); ++k) m.external_force()[k] += f[k];
    m.compute_forces();
    m.end_step(dt);
  }
  const meshes::RingProfile relaxed = profile();
  const meshes::RingProfile& shell = reference.profile;
  REQUIRE(relaxed.z.size() == shell.z.size());
  const double mid = g.bottom_z + 0.5 * g.height;
  std::size_t nearest = 0, peak = 0, shell_peak = 0;
  for (std::size_t k = 0; k < shell.z.size(); ++k) {
    if (std::abs(shell.z[k] - mid) < std::abs(shell.z[nearest] - mid)) nearest = k;
    if (shell.z[k] < mid && relaxed.u_r[k] > relaxed.u_r[peak]) peak = k;
    if (shell.z[k] < mid && shell.u_r[k] > shell.u_r[shell_peak]) shell_peak = k;
  }
  WARN("clamped cylinder, " << reference.nodes << " nodes, " << steps << " steps of " << dt << " s: mid-height "
                            << relaxed.u_r[nearest] << " vs shell " << shell.u_r[nearest] << " m ("
                            << 100.0 * (relaxed.u_r[nearest] / shell.u_r[nearest] - 1.0) << " %), peak at z "
                            << shell.z[peak] - g.bottom_z << " m " << relaxed.u_r[peak] << " vs " << shell.u_r[shell_peak] << " ("
                            << 100.0 * (relaxed.u_r[peak] / shell.u_r[shell_peak] - 1.0) << " %)");
  CHECK(peak == shell_peak);
  CHECK(shell.u_r[shell_peak] > 1.01 * shell.u_r[nearest]);  // the bending layer's overshoot is resolved
  CHECK(relaxed.u_r[nearest] == Approx(shell.u_r[nearest]).epsilon(5e-3));
  CHECK(relaxed.u_r[peak] == Approx(shell.u_r[shell_peak]).epsilon(5e-3));
}
