// Force contributors: forces of several add up, they run in the documented order at the
// documented point of the step, names are unique, and a registration's lifetime is the
// contributor's (also across a move of the DemSystem).
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

constexpr double radius = 1e-3, rho = 2500.0, dt = 1e-4;

// One free particle at rest, no gravity, nothing to touch.
DemSystem lone_particle(DemConfig cfg = {}) {
  DemSystem sys = make_system(elastic_law(1e5), rho, cfg);
  sys.add_particle({0, 0, 0}, radius, 0);
  return sys;
}

ForceContributor constant(const Vec3& f) {
  return [f](Particles& p, double) { p.force[0] += f; };
}

}  // namespace

TEST_CASE("two contributors' constant forces add up: v = (F1 + F2) n dt / m", "[dem][contributors]") {
  DemSystem sys = lone_particle();
  const Vec3 f1(2e-4, 0.0, -1e-4), f2(0.0, 3e-4, 4e-4);
  const ForceRegistration a = sys.add_force_contributor("first", constant(f1));
  const ForceRegistration b = sys.add_force_contributor("second", constant(f2));
  const int n = 200;
  sys.run(n, dt);
  const double m = sphere_mass(radius, rho);
  const Vec3 acc = (f1 + f2) / m;
  for (int d = 0; d < 3; ++d) {
    CHECK(sys.particles().velocity[0][d] == Approx(acc[d] * n * dt).epsilon(1e-12));
    // Velocity Verlet is exact for a constant force: x = a t^2 / 2.
    CHECK(sys.particles().position[0][d] == Approx(0.5 * acc[d] * (n * dt) * (n * dt)).epsilon(1e-12));
  }
}

TEST_CASE("contributors run by ascending order key, then registration order, after gravity", "[dem][contributors]") {
  DemConfig cfg;
  cfg.gravity = {0, 0, -9.81};
  DemSystem sys = lone_particle(cfg);
  std::vector<std::string> calls;
  double seen_fz = 0.0;
  auto record = [&calls](const std::string& name) {
    return [&calls, name](Particles&, double) { calls.push_back(name); };
  };
  const ForceRegistration late = sys.add_force_contributor("late", record("late"), 1);
  const ForceRegistration a = sys.add_force_contributor("a", record("a"));
  const ForceRegistration b = sys.add_force_contributor("b", record("b"));
  auto first_look = [&](Particles& p, double) {
    calls.push_back("early");
    seen_fz = p.force[0].z();
  };
  const ForceRegistration early = sys.add_force_contributor("early", first_look, -1);
  sys.compute_forces();
  const std::vector<std::string> expected = {"early", "a", "b", "late"};
  CHECK(calls == expected);
  CHECK(sys.force_contributor_names() == expected);
  // The first contributor already sees the weight: gravity is applied before them.
  CHECK(seen_fz == Approx(-9.81 * sphere_mass(radius, rho)).epsilon(1e-12));
  calls.clear();
  sys.step(dt);  // forces are current: one evaluation, after the drift
  CHECK(calls == expected);
}

TEST_CASE("a taken name throws naming it and replaces nothing", "[dem][contributors]") {
  DemSystem sys = lone_particle();
  const Vec3 f(1e-4, 0, 0);
  ForceRegistration first = sys.add_force_contributor("membrane contacts", constant(f));
  CHECK_THROWS_AS(sys.add_force_contributor("membrane contacts", constant(-f)), flexmem::Error);
  CHECK_THROWS_WITH(sys.add_force_contributor("membrane contacts", constant(-f)),
                    Catch::Contains("'membrane contacts' is already registered"));
  CHECK_THROWS_WITH(sys.add_force_contributor("", constant(f)), Catch::Contains("name"));
  CHECK_THROWS_WITH(sys.add_force_contributor("empty", ForceContributor{}), Catch::Contains("empty"));
  ContributorDashpots half;  // links without the correction: refused, naming both functions
  half.links = []() -> const std::vector<ParticleDashpot>& { static const std::vector<ParticleDashpot> none; return none; };
  CHECK_THROWS_WITH(sys.add_force_contributor("half dashpots", constant(f), 0, {}, half),
                    Catch::Contains("'half dashpots'") && Catch::Contains("links and correct"));
  sys.run(10, dt);
  CHECK(sys.particles().velocity[0].x() == Approx(f.x() * 10 * dt / sphere_mass(radius, rho)).epsilon(1e-12));
  first.reset();  // the name is free again
  CHECK_NOTHROW(sys.add_force_contributor("membrane contacts", constant(f)));
}

TEST_CASE("a destroyed registration removes its contributor: the velocity stays constant", "[dem][contributors]") {
  DemSystem sys = lone_particle();
  const Vec3 f(0, 0, 5e-4);
  const double m = sphere_mass(radius, rho);
  {
    const ForceRegistration push = sys.add_force_contributor("push", constant(f));
    sys.run(50, dt);
    CHECK(push.active());
  }
  CHECK(sys.force_contributor_names().empty());
  // The half kick of the next step still uses the last evaluation (with the push), then none.
  sys.step(dt);
  const Vec3 v = sys.particles().velocity[0];
  CHECK(v.z() == Approx(f.z() * 50.5 * dt / m).epsilon(1e-12));
  const Vec3 x = sys.particles().position[0];
  sys.run(100, dt);
  CHECK(sys.particles().velocity[0] == v);
  CHECK(sys.particles().position[0].z() == Approx(x.z() + 100 * dt * v.z()).epsilon(1e-12));
}

TEST_CASE("a contributor may remove itself while it runs", "[dem][contributors]") {
  DemSystem sys = lone_particle();
  const Vec3 f(3e-4, 0, 0);
  int calls = 0;
  ForceRegistration once;
  once = sys.add_force_contributor("once", [&](Particles& p, double) {
    p.force[0] += f;
    ++calls;
    once.reset();
  });
  const ForceRegistration after = sys.add_force_contributor("after", [&calls](Particles&, double) { calls += 10; });
  sys.run(5, dt);  // the first evaluation calls both, the later ones only "after"
  CHECK(calls == 1 + 10 * 6);
  CHECK(!once.active());
  CHECK(sys.force_contributor_names() == std::vector<std::string>{"after"});
  // Only the initial evaluation had f: it drives the first half kick alone, dv = f dt / (2 m).
  CHECK(sys.particles().velocity[0].x() == Approx(0.5 * f.x() * dt / sphere_mass(radius, rho)).epsilon(1e-12));
}

TEST_CASE("registrations follow a moved DemSystem and turn inert when it is destroyed", "[dem][contributors]") {
  const Vec3 f(0, 2e-4, 0);
  ForceRegistration push;
  {
    DemSystem before = lone_particle();
    push = before.add_force_contributor("push", constant(f));
    DemSystem sys = std::move(before);
    CHECK(push.active());
    sys.run(20, dt);
    CHECK(sys.particles().velocity[0].y() == Approx(f.y() * 20 * dt / sphere_mass(radius, rho)).epsilon(1e-12));
  }
  CHECK(!push.active());
  push.reset();  // harmless once the system is gone
}
