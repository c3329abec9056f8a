// Servo walls: a packed box is driven to a target stress and held there; a cylinder
// servo does the same radially; prescribed wall velocity moves the wall.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

PlaneWall plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double area) {
  PlaneWall w;
  w.point = point;
  w.normal = normal;
  w.area = area;
  return w;
}

}  // namespace

TEST_CASE("servo plane wall reaches and holds a target stress on a packed box", "[dem][servo]") {
  const double r = 1e-3, L = 8e-3;
  LinearContactParams law = elastic_law(1e5, 5e4, 0.3);
  law.normal_damping_ratio = 0.5;
  law.shear_damping_ratio = 0.2;
  DemSystem sys = make_system(law);
  // 4 x 4 x 4 simple cubic stack, laterally confined (columns cannot buckle), layers 0.1 r apart
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) sys.add_particle({(i + 0.5) * 2 * r, (j + 0.5) * 2 * r, (k + 0.5) * 2.1 * r}, r, 0);
  for (int a = 0; a < 2; ++a) {
    sys.add_plane_wall(plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::Unit(a), L * L));
    sys.add_plane_wall(plane(L * Eigen::Vector3d::Unit(a), -Eigen::Vector3d::Unit(a), L * L));
  }
  sys.add_plane_wall(plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), L * L));
  PlaneWall top = plane({0, 0, 4 * 2.1 * r + 0.5 * r}, -Eigen::Vector3d::UnitZ(), L * L);
  const double target = 2e4;  // Pa: 1.28 N on the 8 mm x 8 mm top
  top.servo.enabled = true;
  top.servo.target_stress = target;
  top.servo.relaxation = 0.2;
  top.servo.max_velocity = 0.05;
  const int t = sys.add_plane_wall(top);
  const double dt = 0.1 * std::sqrt(sphere_mass(r, 2500.0) / 1e5);  // no contacts yet: estimate by hand
  sys.run(40000, dt);
  CHECK(sys.plane_wall_load(t).stress == Approx(target).epsilon(5e-3));
  // hold: every later sample within 1 %
  double worst = 0.0;
  for (int s = 0; s < 50; ++s) {
    sys.run(200, dt);
    worst = std::max(worst, std::abs(sys.plane_wall_load(t).stress / target - 1.0));
  }
  CHECK(worst < 1e-2);
  // force balance of the box: the bottom carries the top load (no gravity)
  CHECK(sys.plane_wall_load(4).normal_force == Approx(sys.plane_wall_load(t).normal_force).epsilon(1e-2));
  CHECK(sys.plane_wall_load(t).force.z() == Approx(target * L * L).epsilon(1e-2));  // pushed up (+z) by particles
}

TEST_CASE("servo cylinder wall reaches a target radial stress, prescribed velocity moves a plane", "[dem][servo]") {
  const double r = 1e-3;
  LinearContactParams law = elastic_law(1e5, 0.0, 0.0);
  law.normal_damping_ratio = 0.6;
  DemSystem sys = make_system(law);
  // 8 spheres in a ring of radius 3 r inside a cylinder, between two planes
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * M_PI * k / 8;
    sys.add_particle({3 * r * std::cos(a), 3 * r * std::sin(a), r}, r, 0);
  }
  CylinderWall c;
  c.radius = 4.5 * r;
  c.height = 2 * r;
  c.servo.enabled = true;
  c.servo.target_stress = 1e3;
  c.servo.relaxation = 0.2;
  c.servo.max_velocity = 0.05;
  sys.add_cylinder_wall(c);
  sys.add_plane_wall(plane({0, 0, 0}, {0, 0, 1}, 1.0));
  sys.add_plane_wall(plane({0, 0, 2 * r}, {0, 0, -1}, 1.0));
  const double dt = 0.1 * std::sqrt(sphere_mass(r, 2500.0) / 1e5);  // no contacts yet: estimate by hand
  sys.run(60000, dt);
  const WallLoad load = sys.cylinder_wall_load(0);
  CHECK(load.stress == Approx(1e3).epsilon(1e-2));
  CHECK(load.contacts == 8);
  CHECK(sys.pair_contact_count() == 8);  // the ring is squeezed shut
  // prescribed velocity: a free plane moves v dt per step
  PlaneWall& p = sys.plane_wall(0);
  p.velocity = {0, 0, -1e-3};
  const double z0 = p.point.z();
  sys.run(100, dt);
  CHECK(sys.plane_wall(0).point.z() == Approx(z0 - 100 * dt * 1e-3).epsilon(1e-12));
}
