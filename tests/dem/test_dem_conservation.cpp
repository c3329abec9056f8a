// Undamped elastic systems: energy drift over 1e5 steps, momentum conservation without walls.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

// 3x3x3 lattice of spheres (spacing a) joined by bonds to their 6 face neighbours and
// touching (without bonds) their in-plane diagonal neighbours: bonds and contacts both act.
DemSystem make_cluster(double shear_stiffness, double contact_shear, std::uint32_t seed) {
  const double a = 2e-3, kn = 1e5;
  DemConfig cfg;
  cfg.track_energy = true;
  DemSystem sys = make_system(elastic_law(kn, contact_shear, contact_shear > 0 ? 10.0 : 0.0), 2500.0, cfg);
  const double r = 0.5 * a * std::sqrt(2.0) * 1.002;  // diagonal neighbours overlap by 0.2 %
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        sys.add_particle({i * a, j * a, k * a}, r, 0, {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)},
                         {5 * u(rng), 5 * u(rng), 5 * u(rng)});
  BondParams bp;
  bp.normal_stiffness = kn;
  bp.shear_stiffness = shear_stiffness;
  const int b = sys.add_bond_params(bp);
  std::vector<std::array<int, 2>> edges;
  auto id = [](int i, int j, int k) { return i + 3 * j + 9 * k; };
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        if (i < 2) edges.push_back({id(i, j, k), id(i + 1, j, k)});
        if (j < 2) edges.push_back({id(i, j, k), id(i, j + 1, k)});
        if (k < 2) edges.push_back({id(i, j, k), id(i, j, k + 1)});
      }
  sys.add_bonds(edges, b);
  return sys;
}

double total_energy(const DemSystem& s) {
  const EnergyBook e = s.energy();
  return e.kinetic() + e.contact_spring + e.bond_spring;
}

}  // namespace

TEST_CASE("undamped bonded cluster with contacts: energy drift over 1e5 steps", "[dem][energy]") {
  DemSystem sys = make_cluster(5e4, 0.0, 7);
  sys.compute_forces();
  REQUIRE(sys.pair_contact_count() > 0);
  const double dt = 0.05 * sys.critical_time_step();
  const double e0 = total_energy(sys);
  double worst = 0.0;
  for (int s = 0; s < 100000; ++s) {
    sys.step(dt);
    if (s % 100 == 0) worst = std::max(worst, std::abs(total_energy(sys) - e0));
  }
  const double drift = std::abs(total_energy(sys) - e0) / e0;
  INFO("relative drift " << drift << ", worst excursion " << worst / e0);
  // Velocity Verlet: bounded O((w dt)^2) oscillation, no secular drift; bound 1e-4.
  CHECK(drift < 1e-4);
  CHECK(worst / e0 < 1e-3);
  const EnergyBook e = sys.energy();
  CHECK(e.dissipated_viscous == 0.0);
  CHECK(e.dissipated_friction == 0.0);
}

TEST_CASE("no walls: linear momentum conserved with friction, angular momentum with central forces", "[dem][energy]") {
  {
    DemSystem sys = make_cluster(5e4, 5e4, 11);  // shear springs on bonds and contacts
    const Eigen::Vector3d p0 = sys.linear_momentum();
    sys.run(20000, 0.05 * sys.critical_time_step());
    const double scale = sys.particles().mass[0] * 0.01;
    CHECK((sys.linear_momentum() - p0).norm() <= 1e-10 * scale);  // round-off only
  }
  {
    DemSystem sys = make_cluster(0.0, 0.0, 13);  // central forces only: no torque about the origin
    const Eigen::Vector3d l0 = sys.angular_momentum();
    sys.run(20000, 0.05 * sys.critical_time_step());
    const double scale = sys.particles().mass[0] * 0.01 * 4e-3 + sys.particles().inertia[0] * 5.0;
    CHECK((sys.angular_momentum() - l0).norm() <= 1e-10 * scale);
  }
}
