// Sphere sliding on a plane with Coulomb friction: deceleration mu g while sliding,
// rolling without slip from v = 5/7 v0 at t = 2 v0 / (7 mu g) (solid sphere).
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

TEST_CASE("sphere sliding on a plane: mu g deceleration and 5/7 rolling transition", "[dem][friction]") {
  const double r = 5e-3, rho = 2500.0, kn = 1e6, mu = 0.3, g = 9.81, v0 = 1.0;
  LinearContactParams law = elastic_law(kn, 0.8e6, mu);
  law.normal_damping_ratio = 0.7;
  DemConfig cfg;
  cfg.gravity = {0, 0, -g};
  cfg.track_energy = true;
  DemSystem sys = make_system(law, rho, cfg);
  const double m = sphere_mass(r, rho);
  const double rest = m * g / kn;  // static overlap: no bounce at the start
  sys.add_particle({0, 0, r - rest}, r, 0, {v0, 0, 0});
  PlaneWall floor;
  floor.normal = {0, 0, 1};
  sys.add_plane_wall(floor);
  const double dt = 0.05 * std::sqrt(m / kn);
  const double t_roll = 2.0 * v0 / (7.0 * mu * g);
  // sliding phase: sample at half the transition time
  while (sys.time() < 0.5 * t_roll) sys.step(dt);
  const double v_half = sys.particles().velocity[0].x();
  CHECK(v_half == Approx(v0 - mu * g * sys.time()).epsilon(2e-3));
  CHECK(sys.particles().angular_velocity[0].y() * r ==
        Approx(2.5 * mu * g * sys.time()).epsilon(5e-3));  // I w' = mu m g r, I = 0.4 m r^2
  while (sys.time() < 2.0 * t_roll) sys.step(dt);
  const double v_end = sys.particles().velocity[0].x();
  CHECK(v_end == Approx(5.0 / 7.0 * v0).epsilon(3e-3));
  CHECK(sys.particles().angular_velocity[0].y() * r == Approx(v_end).epsilon(3e-3));  // no slip
  CHECK(sys.energy().dissipated_friction > 0.0);
}
