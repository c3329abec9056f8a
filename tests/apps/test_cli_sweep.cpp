// `flexmem sweep`: a 2-value x 2-seed sweep of a tiny quick case runs end to end through
// Snakemake, and a second invocation reruns nothing.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/files.hpp"
#include "tests/support/run_flexmem.hpp"
#include "tests/support/tiny_case.hpp"

using flexmem::testing::run_shell;
using flexmem::testing::fresh_dir;
using flexmem::testing::run_flexmem;
using flexmem::testing::slurp;

namespace {

int count_of(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("cli sweep: a 2 x 2 sweep runs through snakemake, and again reruns nothing", "[apps][sweep]") {
  const auto root = fresh_dir("cli-sweep");
  const auto file = flexmem::testing::write_tiny_case_file(root, "rigid", 0.006);  // a few rows are enough
  const auto dir = root / "sweep";
  const auto w = run_flexmem("sweep " + file.string() + " --vary test.confining_stress=40e3,60e3 --seeds 1-2 --quick "
                             "--out " + dir.string());
  INFO(w.output);
  REQUIRE(w.code == 0);
  REQUIRE(std::filesystem::exists(dir / "Snakefile"));
  const auto first = run_shell("cd " + dir.string() + " && snakemake --cores 2");
  INFO(first.output);
  REQUIRE(first.code == 0);
  // Each run is the case with its override: the servo's applied sigma_3 is the swept value.
  for (const auto& [group, sigma3] : {std::pair<std::string, std::string>{"g0", "40000"}, {"g1", "60000"}}) {
    for (const char* seed : {"seed-1", "seed-2"}) {
      const std::string history = slurp(dir / "runs" / group / seed / "history.csv");
      REQUIRE(count_of(history, "\nshear,") > 3);  // rows start with the stage name
      const auto row_start = history.find("\nshear,") + 1;
      // sigma3_applied_Pa is the 8th column (stage, step, time, eps_a, eps_v, eps_v_radial, sigma1, sigma3_applied).
      std::string row = history.substr(row_start, history.find('\n', row_start) - row_start);
      for (int k = 0; k < 7; ++k) row = row.substr(row.find(',') + 1);
      CHECK(std::stod(row.substr(0, row.find(','))) == Approx(std::stod(sigma3)));
    }
  }
  const std::string ensemble = slurp(dir / "ensemble.csv");
  CHECK(count_of(ensemble, "\ntest.confining_stress=40e3,") > 2);
  CHECK(count_of(ensemble, "\ntest.confining_stress=60e3,") > 2);
  CHECK(slurp(dir / "ensemble_differences.csv").find("\ntest.confining_stress=60e3-test.confining_stress=40e3,") != std::string::npos);

  const auto stamp = std::filesystem::last_write_time(dir / "runs" / "g1" / "seed-2" / "checkpoint.h5");
  const auto second = run_shell("cd " + dir.string() + " && snakemake --cores 2");
  INFO(second.output);
  REQUIRE(second.code == 0);
  CHECK(second.output.find("Nothing to be done") != std::string::npos);
  CHECK(std::filesystem::last_write_time(dir / "runs" / "g1" / "seed-2" / "checkpoint.h5") == stamp);

  // Bad input: nothing is written.
  const auto bad = run_flexmem("sweep " + file.string() + " --vary membrane.thicknes=1e-3,2e-3 --out " + (root / "bad").string());
  CHECK(bad.code == 1);
  CHECK(bad.output.find("unknown key 'membrane.thicknes'") != std::string::npos);
  const auto unparsable = run_flexmem("sweep " + file.string() + " --vary test.confining_stress=40e3,,60e3 --out " + (root / "bad").string());
  CHECK(unparsable.code == 1);
  CHECK(unparsable.output.find("an empty value in the list '40e3,,60e3'") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(root / "bad"));
  std::filesystem::remove_all(root);
}
