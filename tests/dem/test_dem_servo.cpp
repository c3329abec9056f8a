// Servo walls: a packed box is driven to a target stress and held there; a cylinder
// servo does the same radially; prescribed wall velocity moves the wall.
#include <catch2/catch.hpp>
#include <algorithm>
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

constexpr double box_r = 1e-3, box_L = 8e-3;
constexpr double box_target = 2e4;  // Pa: 1.28 N on the 8 mm x 8 mm top
constexpr int box_bottom = 4, box_top = 5;
const double box_dt = 0.1 * std::sqrt(sphere_mass(box_r, 2500.0) / 1e5);  // no contacts yet: estimate by hand

// 4 x 4 x 4 simple cubic stack of spheres r = 1 mm, laterally confined by four planes (columns
// cannot buckle), layers 0.1 r apart, on a bottom plane; the top plane is on a servo.
DemSystem servo_box(double integral_steps) {
  const double r = box_r, L = box_L;
  LinearContactParams law = elastic_law(1e5, 5e4, 0.3);
  law.normal_damping_ratio = 0.5;
  law.shear_damping_ratio = 0.2;
  DemSystem sys = make_system(law);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) sys.add_particle({(i + 0.5) * 2 * r, (j + 0.5) * 2 * r, (k + 0.5) * 2.1 * r}, r, 0);
  for (int a = 0; a < 2; ++a) {
    sys.add_plane_wall(plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::Unit(a), L * L));
    sys.add_plane_wall(plane(L * Eigen::Vector3d::Unit(a), -Eigen::Vector3d::Unit(a), L * L));
  }
  sys.add_plane_wall(plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), L * L));
  PlaneWall top = plane({0, 0, 4 * 2.1 * r + 0.5 * r}, -Eigen::Vector3d::UnitZ(), L * L);
  top.servo.enabled = true;
  top.servo.target_stress = box_target;
  top.servo.relaxation = 0.2;
  top.servo.max_velocity = 0.05;
  top.servo.integral_steps = integral_steps;
  sys.add_plane_wall(top);
  return sys;
}

}  // namespace

TEST_CASE("servo plane wall reaches and holds a target stress on a packed box", "[dem][servo]") {
  const double L = box_L, target = box_target, dt = box_dt;
  const int t = box_top;
  DemSystem sys = servo_box(0.0);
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
  CHECK(sys.plane_wall_load(box_bottom).normal_force == Approx(sys.plane_wall_load(t).normal_force).epsilon(1e-2));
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

TEST_CASE("servo following a moving packing: the proportional law's lag, none with the integral term", "[dem][servo]") {
  // The bottom rises at v, so the top must move at v to hold its stress. The proportional law
  // moves it at G e, hence lags by e = v / G = v (sum kn dt + sum cn) / (relaxation area); the
  // integral term supplies the speed itself, so its error goes to zero.
  const double v = 5e-4;  // m/s
  for (const double integral_steps : {0.0, 200.0}) {
    DYNAMIC_SECTION("integral_steps " << integral_steps) {
      DemSystem sys = servo_box(integral_steps);
      sys.run(40000, box_dt);  // at the target, at rest
      sys.plane_wall(box_bottom).velocity = {0, 0, v};
      sys.run(20000, box_dt);  // following
      double error = 0.0, worst = 0.0, response = 0.0;
      const int samples = 50;
      for (int s = 0; s < samples; ++s) {
        sys.run(100, box_dt);
        const WallLoad& load = sys.plane_wall_load(box_top);
        error += (load.stress - box_target) / samples;  // the rising packing pushes on the top: above the target
        worst = std::max(worst, std::abs(load.stress / box_target - 1.0));
        response += (load.stiffness * box_dt + load.damping) / samples;
      }
      const double lag = v * response / (0.2 * box_L * box_L);  // Pa, the proportional law's
      REQUIRE(lag > 0.02 * box_target);  // large enough to tell apart from zero (703.5 Pa, 3.5 % here)
      CHECK(sys.plane_wall(box_top).velocity.z() == Approx(v).epsilon(0.02));  // it follows
      if (integral_steps == 0.0) {
        CHECK(error == Approx(lag).epsilon(0.05));
      } else {
        CHECK(std::abs(error) < 0.02 * lag);
        CHECK(worst < 1e-2);  // and holds the target within 1 %, as the proportional servo at rest
      }
    }
  }
}

TEST_CASE("servo: an integral term shorter than 4 / relaxation steps is refused", "[dem][servo]") {
  PlaneWall w = plane({0, 0, 0}, {0, 0, 1}, 1.0);
  w.servo.relaxation = 0.2;
  w.servo.integral_steps = 19.0;  // 4 / 0.2 = 20: complex roots, the wall would ring
  CHECK_THROWS_WITH(validate(w, "top"), Catch::Contains("servo.integral_steps = 19") && Catch::Contains("4 / servo.relaxation = 20"));
  w.servo.integral_steps = 20.0;
  CHECK_NOTHROW(validate(w, "top"));
  w.servo.integral_steps = 0.0;
  CHECK_NOTHROW(validate(w, "top"));
}
