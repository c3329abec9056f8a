// `flexmem bench` and `flexmem-bench`: the W2 'settle' workload's free fall against its closed
// form, the same figures from both programs, and clear errors for bad input.
#include <catch2/catch.hpp>

#include "tests/support/run_flexmem.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

using flexmem::testing::run_shell;

namespace {

// Two spheres (r 1 mm, 2500 kg/m^3) at rest, far from each other and from the box walls.
std::string two_spheres_file() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flexmem-cli-bench";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "two.data";
  std::ofstream out(path);
  out << "two spheres in free fall\n\n2 atoms\n1 atom types\n\n0 0.0702 xlo xhi\n0 0.0702 ylo yhi\n0 0.0702 zlo zhi\n\n"
         "Atoms\n\n1 1 2.0e-3 2500.0 0.02 0.02 0.05\n2 1 2.0e-3 2500.0 0.05 0.05 0.05\n";
  return path.string();
}

double field(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return NAN;
  return std::stod(m[1].str());
}

}  // namespace

TEST_CASE("bench: free fall in the settle workload, from flexmem-bench and flexmem bench", "[apps][bench]") {
  const std::string data = two_spheres_file();
  const auto lean = run_shell(std::string(FLEXMEM_BENCH_BINARY) + " settle --steps 1000 --data " + data);
  const auto full = run_shell(std::string(FLEXMEM_BINARY) + " bench settle --steps 1000 --data " + data);
  REQUIRE(lean.code == 0);
  REQUIRE(full.code == 0);
  // 1000 steps of 1e-6 s under g = 9.81 m/s^2, no contact: velocity Verlet is exact for a constant
  // force, so z = 0.05 - g t^2 / 2 and the kinetic energy is 2 (m / 2) (g t)^2, m = 2500 (4/3) pi 1e-9.
  const double t = 1000 * 1.0e-6, g = 9.81, m = 2500.0 * 4.0 / 3.0 * M_PI * 1.0e-9;
  const std::string end = "step 1000: particles 2 pair_contacts 0 wall_contacts 0 kinetic_energy ([-0-9.e+]+) J";
  CHECK(field(lean.output, end) == Approx(m * g * g * t * t).epsilon(1e-6));
  CHECK(field(lean.output, "zmin ([-0-9.e+]+) m") == Approx(0.05 - 0.5 * g * t * t).epsilon(1e-6));
  // Both programs run the same workload code: the same end line to every printed digit.
  const std::regex end_line("step 1000:[^\n]*");
  std::smatch a, b;
  REQUIRE(std::regex_search(lean.output, a, end_line));
  REQUIRE(std::regex_search(full.output, b, end_line));
  CHECK(a.str() == b.str());
  CHECK(lean.output.find("peak_rss") != std::string::npos);
}

TEST_CASE("bench: flexmem-bench refuses bad input with one line", "[apps][bench]") {
  const std::string bin = FLEXMEM_BENCH_BINARY;
  CHECK(run_shell(bin + " --help").code == 0);
  const auto unknown = run_shell(bin + " crystal");
  CHECK(unknown.code == 2);
  CHECK(unknown.output.find("crystal") != std::string::npos);
  const auto threads = run_shell(bin + " lattice --threads 0");
  CHECK(threads.code == 2);
  const auto missing = run_shell(bin + " settle --data /nonexistent/w2.data");
  CHECK(missing.code == 1);
  CHECK(missing.output.find("/nonexistent/w2.data") != std::string::npos);
}
