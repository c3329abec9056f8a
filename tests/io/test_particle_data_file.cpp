// Reader of the shared benchmark particle file (LAMMPS data, atom_style sphere).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "io/particle_data_file.hpp"
#include "core/error.hpp"

using namespace flexmem;

namespace {
std::filesystem::path write_tmp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("particle data file: atoms and velocities in id order", "[coupling][bench]") {
  const auto p = write_tmp("flexmem_test_particles.data",
                           "title line\n\n2 atoms\n1 atom types\n\n-1e-3 1e-2 xlo xhi\n-1e-3 1e-2 ylo yhi\n"
                           "-1e-3 1e-2 zlo zhi\n\nAtoms\n\n2 1 2.0e-3 2500.0 3e-3 0 0\n1 1 1.0e-3 2000.0 0 0 0\n\n"
                           "Velocities\n\n1 1e-3 0 0 0 0 5\n2 0 -1e-3 0 0 0 0\n");
  const io::ParticleData d = io::read_particle_data(p.string());
  std::filesystem::remove(p);
  REQUIRE(d.position.size() == 2);
  CHECK(d.radius[0] == 0.5e-3);  // diameter / 2, id 1 first
  CHECK(d.radius[1] == 1.0e-3);
  CHECK(d.density[0] == 2000.0);
  CHECK(d.position[1].x() == 3e-3);
  CHECK(d.velocity[0].x() == 1e-3);
  CHECK(d.angular_velocity[0].z() == 5.0);
  CHECK(d.box_hi.z() == 1e-2);
}

TEST_CASE("particle data file: malformed lines are rejected with file and line", "[coupling][bench]") {
  const auto p = write_tmp("flexmem_test_particles_bad.data", "t\n\n2 atoms\n\nAtoms\n\n1 1 -2e-3 2500 0 0 0\n");
  CHECK_THROWS_WITH(io::read_particle_data(p.string()), Catch::Matchers::Contains(":7: diameter"));
  std::filesystem::remove(p);
  CHECK_THROWS_WITH(io::read_particle_data("/nonexistent/w1.data"), Catch::Matchers::Contains("cannot open"));
}
