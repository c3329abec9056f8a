// Engine mechanics: neighbour list vs brute force, determinism at any thread count,
// in-memory checkpoint restart, radial fixity, prescribed velocity, density scaling, gravity.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

// A random loose box of polydisperse spheres under gravity with walls, friction and damping.
DemSystem make_box(int threads, int n = 300, std::uint32_t seed = 5) {
  LinearContactParams law = elastic_law(1e5, 5e4, 0.4);
  law.normal_damping_ratio = 0.3;
  law.shear_damping_ratio = 0.1;
  DemConfig cfg;
  cfg.threads = threads;
  cfg.gravity = {0, 0, -9.81};
  cfg.track_energy = true;
  DemSystem sys(cfg);
  const int m = sys.add_material({2500.0, 1.0, 0.1});
  sys.set_contact(m, m, law);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double L = 0.02;
  for (int k = 0; k < n; ++k)
    sys.add_particle({L * u(rng), L * u(rng), 2 * L * u(rng)}, 0.6e-3 + 0.4e-3 * u(rng), m,
                     {0.1 * (u(rng) - 0.5), 0.1 * (u(rng) - 0.5), 0}, {u(rng), u(rng), u(rng)});
  for (int a = 0; a < 3; ++a) {
    PlaneWall lo, hi;
    lo.normal = Eigen::Vector3d::Unit(a);
    hi.normal = -Eigen::Vector3d::Unit(a);
    hi.point = (a == 2 ? 2 * L : L) * Eigen::Vector3d::Unit(a);
    lo.point = 0.8e-3 * Eigen::Vector3d::Unit(a);  // some particles start touching
    sys.add_plane_wall(lo);
    sys.add_plane_wall(hi);
  }
  return sys;
}

}  // namespace

TEST_CASE("neighbour list holds exactly the pairs within r_i + r_j + skin", "[dem][neighbours]") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> x(2000);
  std::vector<double> r(2000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = {0.05 * u(rng), 0.05 * u(rng), 0.01 * u(rng)};
    r[i] = 0.5e-3 + 1e-3 * u(rng);
  }
  const double skin = 2e-4;
  const NeighbourList list = build_neighbour_list(x, r, skin, PairExclusions{}, 2);
  std::set<std::pair<int, int>> got, brute;
  for (int i = 0; i + 1 < static_cast<int>(list.row_start.size()); ++i)
    for (int q = list.row_start[i]; q < list.row_start[i + 1]; ++q) got.insert({i, list.partner[q]});
  for (int i = 0; i < 2000; ++i)
    for (int j = i + 1; j < 2000; ++j)
      if ((x[i] - x[j]).norm() < r[i] + r[j] + skin) brute.insert({i, j});
  CHECK(got == brute);
  CHECK(static_cast<int>(got.size()) == list.pairs());  // no duplicates
}

TEST_CASE("same case, any thread count: bitwise identical", "[dem][determinism]") {
  // 3000 particles: above the serial threshold, so two threads really split the work.
  DemSystem a = make_box(2, 3000), b = make_box(2, 3000), c = make_box(1, 3000);
  for (int s = 0; s < 400; ++s) {
    a.step(1e-6);
    b.step(1e-6);
    c.step(1e-6);
  }
  REQUIRE(a.threads() == 2);
  REQUIRE(a.pair_contact_count() > 0);
  CHECK(same_bits(a.particles().position, b.particles().position));
  CHECK(same_bits(a.particles().angular_velocity, b.particles().angular_velocity));
  CHECK(a.energy().dissipated_friction == b.energy().dissipated_friction);
  CHECK(a.plane_wall_load(4).normal_force == b.plane_wall_load(4).normal_force);
  // one thread sums every particle's forces in the same order as two
  CHECK(same_bits(a.particles().position, c.particles().position));
  CHECK(same_bits(a.particles().velocity, c.particles().velocity));
  CHECK(same_bits(a.particles().angular_velocity, c.particles().angular_velocity));
  CHECK(a.energy().dissipated_friction == c.energy().dissipated_friction);
}

TEST_CASE("small systems: thread count changes nothing, bitwise", "[dem][determinism]") {
  DemSystem a = make_box(1), c = make_box(2);
  for (int s = 0; s < 3000; ++s) {
    a.step(1e-6);
    c.step(1e-6);
  }
  REQUIRE(a.neighbour_builds() > 1);
  CHECK(same_bits(a.particles().position, c.particles().position));
}

TEST_CASE("checkpoint: get_state / put_state restarts bitwise identically", "[dem][checkpoint]") {
  DemSystem ref = make_box(1);
  DemSystem run = make_box(1);
  ref.run(1500, 1e-6);
  run.run(1500, 1e-6);
  const DemState saved = run.get_state();
  REQUIRE(!saved.contacts.empty());
  REQUIRE(!saved.wall_contacts.empty());
  ref.run(1500, 1e-6);
  DemSystem restarted(saved);
  restarted.run(1500, 1e-6);
  CHECK(same_bits(ref.particles().position, restarted.particles().position));
  CHECK(same_bits(ref.particles().velocity, restarted.particles().velocity));
  CHECK(ref.time() == restarted.time());
  CHECK(ref.step_count() == restarted.step_count());
  CHECK(ref.energy().dissipated_viscous == restarted.energy().dissipated_viscous);
}

TEST_CASE("radial fixity keeps the radius, prescribed velocity is followed exactly", "[dem][fixity]") {
  DemConfig cfg;
  cfg.gravity = {0, 0, -9.81};
  DemSystem sys = make_system(elastic_law(1e5), 2500.0, cfg);
  const int a = sys.add_particle({0.01, 0, 0}, 1e-3, 0, {0.3, 0.2, 0.1});
  const int b = sys.add_particle({0, 0.05, 0}, 1e-3, 0);
  sys.particles().fixity[a] = fix_radial;
  sys.particles().fixity[b] = fix_translation;
  sys.particles().prescribed_velocity[b] = {0, 0, 0.25};
  const ForceRegistration push = sys.add_force_contributor("radial push", [a](Particles& p, double) {  // resisted
    const Vec3 er = Vec3(p.position[a].x(), p.position[a].y(), 0).normalized();
    p.force[a] += 1e-3 * er;
  });
  const double dt = 1e-5;
  sys.run(1000, dt);
  const Vec3 xa = sys.particles().position[a];
  // v_r held at 0; tangential speed only changes direction, so the radius grows only O(dt^2)
  // (each drift step moves tangentially: the radius grows by N (v dt)^2 / (2 R^2) = 2e-5 R only)
  CHECK(std::hypot(xa.x(), xa.y()) == Approx(0.01).epsilon(5e-5));
  CHECK(std::atan2(xa.y(), xa.x()) * 0.01 == Approx(0.2 * 1000 * dt).epsilon(1e-4));  // arc length
  CHECK(xa.z() == Approx(0.1 * 1000 * dt - 0.5 * 9.81 * std::pow(1000 * dt, 2)).epsilon(1e-6));  // axial free
  CHECK(sys.particles().position[b].z() == Approx(0.25 * 1000 * dt).epsilon(1e-12));
  CHECK(sys.particles().position[b].x() == 0.0);
}

TEST_CASE("density scaling scales inertia, not weight, gravity gives free fall", "[dem][gravity]") {
  DemConfig cfg;
  cfg.gravity = {0, 0, -9.81};
  DemSystem sys(cfg);
  const int m1 = sys.add_material({2500.0, 1.0, 0.0});
  const int m2 = sys.add_material({2500.0, 100.0, 0.0});
  sys.set_contact(m1, m1, elastic_law(1e5));
  sys.set_contact(m1, m2, elastic_law(1e5));
  sys.set_contact(m2, m2, elastic_law(1e5));
  sys.add_particle({0, 0, 0}, 1e-3, m1);
  sys.add_particle({1, 0, 0}, 1e-3, m2);
  CHECK(sys.particles().mass[1] == Approx(100.0 * sys.particles().mass[0]));
  sys.run(1000, 1e-4);
  // z = -g t^2 / 2 for the true density; scaled: the weight stays, inertia x100 -> g / 100
  CHECK(sys.particles().position[0].z() == Approx(-0.5 * 9.81 * 0.01).epsilon(1e-9));
  CHECK(sys.particles().position[1].z() == Approx(-0.5 * 0.0981 * 0.01).epsilon(1e-9));
}

TEST_CASE("no contact between two materials: they pass through each other and a wall, free fall exact", "[dem][no_contact]") {
  DemConfig cfg;
  cfg.gravity = {0, 0, -9.81};
  DemSystem sys(cfg);
  const int a = sys.add_material({2500.0, 1.0, 0.0});
  const int b = sys.add_material({2500.0, 1.0, 0.0});
  const int wall = sys.add_material({2500.0, 1.0, 0.0});
  sys.set_contact(a, a, elastic_law(1e5));
  sys.set_contact(b, b, elastic_law(1e5));
  sys.set_contact(a, b, elastic_law(1e5));
  sys.set_no_contact(a, b);          // replaces the law just set
  sys.set_contact(wall, a, elastic_law(1e5));
  sys.set_no_contact(wall, b);
  PlaneWall floor;
  floor.material = wall;
  sys.add_plane_wall(floor);
  // Particle 0 (a) rests on the floor; particle 1 (b) starts overlapping it and falls through both.
  const double r = 1e-3, z0 = 1.5e-3;
  sys.add_particle({0, 0, r}, r, a);
  sys.add_particle({0, 0, z0}, r, b);
  CHECK(sys.interacts(a, a));
  CHECK_FALSE(sys.interacts(b, a));
  const double dt = 0.2 * sys.critical_time_step();
  const int steps = 2000;
  sys.run(steps, dt);
  const double t = steps * dt;
  // Velocity Verlet integrates constant acceleration exactly: z = z0 - g t^2 / 2.
  CHECK(sys.particles().position[1].z() == Approx(z0 - 0.5 * 9.81 * t * t).epsilon(1e-12));
  // Particle 0 is held by the floor: undamped, it oscillates between overlap 0 and 2 m g / k.
  const double sag = 9.81 * 4.0 / 3.0 * M_PI * r * r * r * 2500.0 / 1e5;
  CHECK(r - sys.particles().position[0].z() >= -1e-15);
  CHECK(r - sys.particles().position[0].z() <= 2.0 * sag * (1 + 1e-6));
  CHECK(sys.pair_contact_count() == 0);
}

TEST_CASE("growing spheres: radii_changed keeps the list, same bits as a rebuild at every growth", "[dem][neighbours]") {
  // 512 spheres on a cubic grid (spacing 2.1 mm, r 0.9-1 mm, small random velocities) grow by
  // 15 % over 2000 steps in updates every 10 steps, as the specimen's generation does, until they
  // press on each other. One copy rebuilds its list at each update, the other keeps it while
  // growth + displacement stay below skin / 2. Pairs outside r_i + r_j carry no force, so the
  // kept list must give the same trajectory to the bit, with fewer builds.
  auto make = [] {
    LinearContactParams law = elastic_law(1e5, 5e4, 0.4);
    law.normal_damping_ratio = 0.3;
    law.shear_damping_ratio = 0.1;
    DemConfig cfg;
    cfg.threads = 1;
    cfg.track_energy = true;
    DemSystem sys(cfg);
    const int m = sys.add_material({2500.0, 1.0, 0.1});
    sys.set_contact(m, m, law);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b)
        for (int c = 0; c < 8; ++c)
          sys.add_particle({2.1e-3 * a, 2.1e-3 * b, 2.1e-3 * c}, 0.9e-3 + 0.1e-3 * u(rng), m,
                           {0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5)});
    return sys;
  };
  DemSystem rebuilt = make(), kept = make();
  const std::vector<double> r0 = rebuilt.particles().radius;
  auto grow = [&](DemSystem& s, double fraction, bool keep) {
    Particles& p = s.particles();
    for (int i = 0; i < p.size(); ++i) {
      const double r = r0[i] * (1.0 + 0.15 * fraction);
      p.radius[i] = r;
      p.mass[i] = 4.0 / 3.0 * M_PI * r * r * r * 2500.0;  // the material's density, scale 1
      p.inertia[i] = 0.4 * p.mass[i] * r * r;
    }
    if (keep)
      s.radii_changed();
    else
      s.invalidate_neighbours();
  };
  for (int s = 0; s < 2000; ++s) {
    if (s % 10 == 0) {
      grow(rebuilt, s / 2000.0, false);
      grow(kept, s / 2000.0, true);
    }
    rebuilt.step(1e-6);
    kept.step(1e-6);
  }
  REQUIRE(kept.pair_contact_count() > 500);  // the grid is pressed together: most neighbours touch
  CHECK(rebuilt.neighbour_builds() >= 200);
  // The growth (0.7 um per update, 140 um in all) uses up skin / 4 (24 um) about every 33
  // updates: some rebuilds, far fewer than 200.
  CHECK(kept.neighbour_builds() > 3);
  CHECK(kept.neighbour_builds() < 40);
  CHECK(same_bits(rebuilt.particles().position, kept.particles().position));
  CHECK(same_bits(rebuilt.particles().velocity, kept.particles().velocity));
  CHECK(same_bits(rebuilt.particles().angular_velocity, kept.particles().angular_velocity));
  CHECK(rebuilt.energy().dissipated_friction == kept.energy().dissipated_friction);
  CHECK(rebuilt.energy().dissipated_viscous == kept.energy().dissipated_viscous);
}
