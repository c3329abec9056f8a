// `flexmem triaxial --reuse`: a finished run of the same case is kept, a run of another case is
// refused rather than replaced.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/files.hpp"
#include "tests/support/run_flexmem.hpp"
#include "tests/support/tiny_case.hpp"

using flexmem::testing::fresh_dir;
using flexmem::testing::run_flexmem;

TEST_CASE("cli triaxial --reuse: nothing reruns for the same case, another case is refused", "[apps][reuse]") {
  const auto root = fresh_dir("cli-reuse");
  const auto file = flexmem::testing::write_tiny_case_file(root, "rigid", 0.004);  // a few rows are enough
  const std::string run = "triaxial " + file.string() + " --quick --reuse --no-plots -q --out " +
                          (root / "run").string();
  const auto first = run_flexmem(run);
  INFO(first.output);
  REQUIRE(first.code == 0);
  const auto stamp = std::filesystem::last_write_time(root / "run" / "checkpoint.h5");
  // --threads differs: results do not depend on it, so the run is still the same case.
  const auto again = run_flexmem(run + " --threads 2");
  INFO(again.output);
  REQUIRE(again.code == 0);
  CHECK(again.output.find("already finished") != std::string::npos);
  CHECK(std::filesystem::last_write_time(root / "run" / "checkpoint.h5") == stamp);
  const auto other = run_flexmem(run + " --set test.confining_stress=60e3");
  CHECK(other.code == 1);
  CHECK(other.output.find("holds a run of another case (there: confining_stress = 50000; asked for: confining_stress = 60000)") !=
        std::string::npos);
  CHECK(std::filesystem::last_write_time(root / "run" / "checkpoint.h5") == stamp);
  std::filesystem::remove_all(root);
}
