// A DEM run restarted from a real HDF5 checkpoint is bitwise identical to one that did not stop.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/dem_state_file.hpp"
#include "dem/system.hpp"
#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem;
using namespace flexmem::dem;
using namespace flexmem::io;

using flexmem::dem::testing::same_bits;

namespace {

// Spheres in a cylinder between two planes (top one servo-controlled, with an integral term), gravity, friction,
// damping, local damping, a few bonds, a fixed and a radially fixed particle.
DemSystem make_case() {
  DemConfig cfg;
  cfg.gravity = {0, 0, -9.81};
  cfg.track_energy = true;
  DemSystem sys(cfg);
  const int m = sys.add_material({2500.0, 2.0, 0.05});
  LinearContactParams law;
  law.normal_stiffness = 1e5;
  law.shear_stiffness = 5e4;
  law.friction = 0.4;
  law.normal_damping_ratio = 0.3;
  law.shear_damping_ratio = 0.1;
  sys.set_contact(m, m, law);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double a = 2 * M_PI * u(rng), rr = 6e-3 * std::sqrt(u(rng));
    sys.add_particle({rr * std::cos(a), rr * std::sin(a), 0.02 * u(rng)}, 0.7e-3 + 0.3e-3 * u(rng), m,
                     {0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5), 0});
  }
  BondParams bp;
  bp.normal_stiffness = 5e4;
  bp.shear_stiffness = 2e4;
  bp.normal_damping_ratio = 0.1;
  const std::vector<std::array<int, 2>> edges{{0, 1}, {1, 2}, {2, 3}, {10, 11}};
  sys.add_bonds(edges, sys.add_bond_params(bp));
  sys.particles().fixity[5] = fix_all;
  sys.particles().fixity[6] = fix_radial;
  CylinderWall c;
  c.radius = 8e-3;
  c.height = 0.02;
  sys.add_cylinder_wall(c);
  PlaneWall bottom;
  bottom.point = {0, 0, -1e-3};
  sys.add_plane_wall(bottom);
  PlaneWall top;
  top.point = {0, 0, 0.021};
  top.normal = {0, 0, -1};
  top.area = M_PI * 64e-6;
  top.servo.enabled = true;
  top.servo.target_stress = 50.0;
  top.servo.max_velocity = 0.05;
  top.servo.integral_steps = 50.0;
  sys.add_plane_wall(top);
  return sys;
}

}  // namespace

TEST_CASE("DEM restart from an HDF5 checkpoint is bitwise identical to the uninterrupted run", "[coupling][checkpoint]") {
  const double dt = 5e-6;
  DemSystem ref = make_case();
  DemSystem run = make_case();
  ref.run(2000, dt);
  run.run(2000, dt);
  const auto path = std::filesystem::temp_directory_path() / "flexmem_test_dem_checkpoint.h5";
  io::write_dem_checkpoint(path, run.get_state());
  ref.run(2000, dt);
  DemSystem restarted(io::read_dem_checkpoint(path));
  std::filesystem::remove(path);
  const DemState s = restarted.get_state();
  REQUIRE(!s.contacts.empty());
  REQUIRE(!s.wall_contacts.empty());
  REQUIRE(s.plane_walls[1].servo.integral_speed != 0.0);  // the servo's integral term is part of the state
  restarted.run(2000, dt);
  CHECK(restarted.step_count() == 4000);
  CHECK(same_bits(ref.particles().position, restarted.particles().position));
  CHECK(same_bits(ref.particles().velocity, restarted.particles().velocity));
  CHECK(same_bits(ref.particles().angular_velocity, restarted.particles().angular_velocity));
  CHECK(ref.plane_wall(1).point.z() == restarted.plane_wall(1).point.z());  // servo state
  CHECK(ref.energy().dissipated_friction == restarted.energy().dissipated_friction);
  CHECK(ref.bonds()[0].shear == restarted.bonds()[0].shear);
}

TEST_CASE("a DEM checkpoint with a missing dataset is rejected by name", "[coupling][checkpoint]") {
  const auto path = std::filesystem::temp_directory_path() / "flexmem_test_dem_checkpoint_bad.h5";
  {
    io::H5File f = io::H5File::create(path.string());
    f.write("dem/clock", std::vector<double>{0.0, 0.0});
  }
  CHECK_THROWS_WITH(io::read_dem_checkpoint(path), Catch::Matchers::Contains("config/vectors"));
  std::filesystem::remove(path);
}
