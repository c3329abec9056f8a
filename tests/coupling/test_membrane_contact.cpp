// DEM sphere against the FEM membrane in one time loop: point load on a tensioned
// membrane vs the analytical log profile, rolling across many triangles without force
// spikes, one force at a shared vertex, exact momentum exchange, and the candidate lists
// missing no contact that a search of every triangle finds.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <random>

#include "coupling/coupled_membrane_system.hpp"
#include "tests/support/flat_meshes.hpp"

using namespace flexmem;
using Eigen::Vector3d;

namespace {

fem::ExplicitMembraneParams latex(double damping_rate) {
  fem::ExplicitMembraneParams p;
  p.material = {1.25e6, 0.2, 3e-4};
  p.density = 1000.0;
  p.damping_rate = damping_rate;
  return p;
}

coupling::MembraneContactParams contact_law() {
  coupling::MembraneContactParams c;
  c.law.normal_stiffness = 200.0;
  c.law.shear_stiffness = 100.0;
  c.law.friction = 0.5;
  c.law.normal_damping_ratio = 0.3;
  c.surface_offset = 0.0;
  c.skin = 2e-4;
  return c;
}

// One sphere of radius r (density 2500) in a DEM system with the given gravity and local damping.
dem::DemSystem one_sphere(const Vector3d& position, double radius, const Vector3d& gravity, double local_damping) {
  dem::DemConfig config;
  config.gravity = gravity;
  config.threads = 1;
  dem::DemSystem system(config);
  dem::Material material;
  material.local_damping = local_damping;
  const int m = system.add_material(material);
  system.add_particle(position, radius, m);
  return system;
}

}  // namespace

TEST_CASE("membrane contact: sphere on a tensioned membrane gives the log point-load profile", "[coupling][membrane]") {
  // Disk of radius 20 mm cut from a 1 mm lattice, boundary held, pre-stretched by eps0 = 2 %.
  const auto disk = testing::flat_disk(testing::flat_lattice(46, 52, 1e-3), Vector3d(23e-3, 22e-3, 0), 20e-3);
  const double eps0 = 0.02;
  meshes::SurfaceMesh reference = disk;
  for (auto& x : reference.nodes) x /= 1.0 + eps0;
  fem::ExplicitMembrane membrane(reference, latex(400.0));
  membrane.positions() = disk.nodes;
  for (int v : disk.node_sets.at("boundary")) membrane.prescribe_velocity(v, Vector3d::Zero());

  const double r = 2e-3;
  dem::DemSystem dem = one_sphere(Vector3d(0.0, 0.0, r - 1e-6), r, Vector3d(0, 0, -9.81), 0.3);
  coupling::MembraneContacts contacts(disk, contact_law(), r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  const double dt = 0.5 * coupled.critical_time_step();
  for (int step = 0; step < 8000; ++step) coupled.step(dt);

  // Tension of the SVK membrane under equal biaxial stretch: N = t S = t E/(1-nu) (eps0 + eps0^2/2).
  const double tension = 3e-4 * 1.25e6 / 0.8 * (eps0 + 0.5 * eps0 * eps0);
  const double load = dem.particles().mass[0] * 9.81;
  auto ring_height = [&](double radius) {
    double sum = 0.0;
    int count = 0;
    for (const auto& x : membrane.positions()) {
      if (std::abs(std::hypot(x.x(), x.y()) - radius) < 0.6e-3) {
        sum += x.z();
        ++count;
      }
    }
    return sum / count;
  };
  // w(r) = P / (2 pi N) ln(a / r): compare the drop between two rings, independent of a.
  const double r1 = 6e-3, r2 = 12e-3;
  const double expected = load / (2.0 * M_PI * tension) * std::log(r2 / r1);
  const double measured = ring_height(r2) - ring_height(r1);
  CHECK(measured == Approx(expected).epsilon(0.05));
  CHECK(contacts.stats().contacts == 1);
  CHECK(contacts.stats().normal_force_sum == Approx(load).epsilon(1e-2));  // nearly at rest: N = m g
}

TEST_CASE("membrane contact: a sphere rolling across many triangles feels no spikes at edges", "[coupling][membrane]") {
  const auto mesh = testing::flat_lattice(18, 20, 0.5e-3);
  fem::ExplicitMembrane membrane(mesh, latex(0.0));
  for (int v = 0; v < static_cast<int>(mesh.nodes.size()); ++v) membrane.prescribe_velocity(v, Vector3d::Zero());
  const double r = 2e-3;
  const auto law = contact_law();
  dem::DemSystem dem = one_sphere(Vector3d(1.5e-3, 1.7e-3, r), r, Vector3d(0, 0, -9.81), 0.0);
  const double weight = dem.particles().mass[0] * 9.81;
  dem.particles().position[0].z() = r - weight / law.law.normal_stiffness;  // start at rest on the surface
  dem.particles().velocity[0] = Vector3d(0.4, 0.3, 0.0);
  dem.particles().angular_velocity[0] = Vector3d(-0.3, 0.4, 0.0) / r;  // rolling without slip
  coupling::MembraneContacts contacts(mesh, law, r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  double worst = 0.0;
  int multiple = 0;
  for (int step = 0; step < 1200; ++step) {  // 12 ms: 6 mm of travel over 0.5 mm triangles
    coupled.step(1e-5);
    worst = std::max(worst, std::abs(contacts.stats().normal_force_sum - weight) / weight);
    if (contacts.stats().contacts != 1) ++multiple;
  }
  CHECK(dem.particles().position[0].x() > 5.0e-3);
  CHECK(multiple == 0);
  CHECK(worst < 1e-6);  // flat surface: the normal force stays m g to round-off
  CHECK(dem.particles().velocity[0].x() == Approx(0.4).epsilon(1e-6));  // rolling: no friction work
}

TEST_CASE("membrane contact: a sphere pushed on a vertex of six triangles gets one force", "[coupling][membrane]") {
  const auto mesh = testing::flat_lattice(7, 7, 1e-3);
  const int vertex = 3 * 7 + 3;
  fem::ExplicitMembrane membrane(mesh, latex(0.0));
  for (int v = 0; v < static_cast<int>(mesh.nodes.size()); ++v) membrane.prescribe_velocity(v, Vector3d::Zero());
  const double r = 1e-3, overlap = 1e-5;
  dem::DemSystem dem = one_sphere(mesh.nodes[vertex] + Vector3d(0, 0, r - overlap), r, Vector3d::Zero(), 0.0);
  coupling::MembraneContacts contacts(mesh, contact_law(), r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  coupled.step(1e-9);
  CHECK(contacts.stats().contacts == 1);
  // One linear spring: F = kn * overlap (the sphere barely moved in 1e-9 s).
  CHECK(dem.particles().force[0].z() == Approx(200.0 * overlap).epsilon(1e-6));
  Vector3d reaction = Vector3d::Zero();
  for (const auto& f : membrane.external_force()) reaction += f;
  CHECK((reaction + dem.particles().force[0]).norm() < 1e-15);
}

TEST_CASE("membrane contact: sphere and free membrane exchange momentum exactly", "[coupling][membrane]") {
  const auto mesh = testing::flat_lattice(9, 9, 1e-3);
  fem::ExplicitMembrane membrane(mesh, latex(0.0));
  const double r = 1e-3;
  dem::DemSystem dem = one_sphere(Vector3d(4e-3, 3.5e-3, r + 1e-5), r, Vector3d::Zero(), 0.0);
  dem.particles().velocity[0] = Vector3d(0.01, 0.0, -0.2);
  auto momentum = [&] {
    Vector3d total = dem.particles().mass[0] * dem.particles().velocity[0];
    for (std::size_t k = 0; k < membrane.masses().size(); ++k) total += membrane.masses()[k] * membrane.velocities()[k];
    return total;
  };
  const Vector3d before = momentum();
  coupling::MembraneContacts contacts(mesh, contact_law(), r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  const double dt = 0.3 * coupled.critical_time_step();
  int touched = 0;
  for (int step = 0; step < 3000; ++step) {
    coupled.step(dt);
    touched += contacts.stats().contacts > 0;
  }
  CHECK(touched > 10);
  CHECK((momentum() - before).norm() < 1e-12 * before.norm());
}

TEST_CASE("membrane contact: the coupled stable step counts every contact of a particle", "[coupling][membrane]") {
  // A floor (z = 0) and a wall (x = 0) of triangles, one mesh; a sphere in the corner touches both.
  const auto floor = testing::flat_lattice(8, 8, 1e-3);
  meshes::SurfaceMesh corner = floor;
  const int n = static_cast<int>(floor.nodes.size());
  for (const auto& x : floor.nodes) corner.nodes.emplace_back(0.0, x.y(), x.x() + 0.2e-3);  // the wall, clear of the floor
  for (const auto& t : floor.triangles) corner.triangles.push_back({t[0] + n, t[2] + n, t[1] + n});  // normal +x
  fem::ExplicitMembraneParams heavy = latex(0.0);
  heavy.mass_scaling = 1e6;  // nodes far heavier than the sphere: the sphere sets the step
  fem::ExplicitMembrane membrane(corner, heavy);
  for (int v = 0; v < static_cast<int>(corner.nodes.size()); ++v) membrane.prescribe_velocity(v, Vector3d::Zero());
  const double r = 1e-3, overlap = 1e-5;
  dem::DemSystem dem = one_sphere(Vector3d(r - overlap, 3e-3, r - overlap), r, Vector3d::Zero(), 0.0);
  auto law = contact_law();
  law.law.normal_stiffness = 2e5;
  law.law.shear_stiffness = 1e5;
  coupling::MembraneContacts contacts(corner, law, r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  const double before = coupled.critical_time_step();  // no contact evaluated yet: one spring at most
  coupled.step(1e-9);
  REQUIRE(contacts.stats().contacts == 2);
  const double after = coupled.critical_time_step();
  CHECK(after < before);
  // By hand: one normal spring per axis, omega^2 = kn / m; the central-difference limit 2 / omega
  // is exceeded by no estimate; the rotation (I = 0.4 m r^2) with two shear springs, omega^2 =
  // 2 kt r^2 / I, is the stiffer mode here.
  const double m = dem.particles().mass[0];
  const double inertia = 0.4 * m * r * r;
  CHECK(after <= 2.0 / std::sqrt(law.law.normal_stiffness / m));
  CHECK(after <= 2.0 / std::sqrt(2.0 * law.law.shear_stiffness * r * r / inertia));
  CHECK(after >= 0.25 * 2.0 / std::sqrt(2.0 * law.law.shear_stiffness * r * r / inertia));  // not needlessly small
}

TEST_CASE("membrane contact: the candidate lists miss no contact that a search of every triangle finds", "[coupling][membrane]") {
  // A wavy membrane (faces, edges, vertices and creases in reach) whose nodes drift, 36 spheres moving
  // over it, a thin skin so that the lists are kept over many steps and rebuilt many times.
  auto mesh = testing::flat_lattice(16, 16, 1e-3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& x : mesh.nodes) x.z() += 2e-4 * u(rng);
  fem::ExplicitMembrane membrane(mesh, latex(0.0));
  for (int v = 0; v < static_cast<int>(mesh.nodes.size()); ++v) membrane.prescribe_velocity(v, Vector3d(0.0, 0.0, 0.03 + 0.01 * u(rng)));  // and it onto them
  coupling::MembraneContactParams law = contact_law();
  law.surface_offset = 1.5e-4;
  law.skin = 5e-5;
  dem::DemConfig config;
  config.threads = 1;
  dem::DemSystem dem(config);
  const int material = dem.add_material(dem::Material{});
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {  // 2.4 mm apart: the spheres never touch each other
      const double r = 0.8e-3 + 0.3e-3 * u(rng);
      const int i = dem.add_particle(Vector3d(3e-3 + 2.4e-3 * a, 2.5e-3 + 2.4e-3 * b, r + law.surface_offset + 1e-4 + 1e-4 * u(rng)), r, material);
      dem.particles().velocity[i] = Vector3d(0.02 * u(rng), 0.02 * u(rng), -0.05 + 0.01 * u(rng));  // onto the membrane
    }
  coupling::MembraneContacts contacts(mesh, law, 1.1e-3);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  const coupling::SurfaceTopology topology = coupling::make_surface_topology(mesh);
  std::vector<int> every(mesh.triangles.size());
  std::iota(every.begin(), every.end(), 0);
  int missed = 0, found = 0, features = 0;
  for (int step = 0; step < 1500; ++step) {  // 1.5 ms: up to 0.2 mm of travel, 4 skins
    coupled.step(1e-6);
    const auto& p = dem.particles();
    for (int i = 0; i < p.size(); ++i) {
      const auto all = coupling::sphere_triangle_contacts(p.position[i], p.radius[i], law.surface_offset, membrane.positions(),
                                                          mesh.triangles, topology, every);
      missed += contacts.particle_contacts()[i] != static_cast<int>(all.size());
      found += static_cast<int>(all.size());
      for (const auto& c : all) features += c.feature != coupling::TriangleFeature::face;
    }
  }
  CHECK(missed == 0);
  CHECK(found > 3000);     // thousands of sphere-triangle contacts
  CHECK(features > 100);   // edges and vertices among them
  CHECK(contacts.stats().list_builds > 10);
}
