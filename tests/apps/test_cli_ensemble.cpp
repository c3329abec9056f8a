// `flexmem compare --seeds --jobs`: every seed and boundary in parallel processes, mean and
// standard error per boundary, finished seeds reused, bad seed ranges and job counts refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/csv_table.hpp"
#include "tests/support/files.hpp"
#include "tests/support/run_flexmem.hpp"
#include "tests/support/tiny_case.hpp"

using flexmem::testing::fresh_dir;
using flexmem::testing::run_flexmem;
using flexmem::testing::slurp;

using Table = flexmem::testing::CsvTable;
using flexmem::testing::read_csv;

namespace {

double history_q_at(const std::filesystem::path& run, double e) { return flexmem::testing::history_value_at(run, "q_Pa", e); }

}  // namespace

TEST_CASE("cli compare --seeds: two seeds in two processes, statistics from the runs, reused when run again", "[apps][ensemble]") {
  const auto root = fresh_dir("cli-ensemble");
  const auto file = flexmem::testing::write_tiny_case_file(root, "rigid", 0.006);  // a few rows are enough
  const auto out = root / "ensemble";
  const std::string args = "compare " + file.string() + " --boundaries rigid,ball --seeds 1-2 "
                           "--jobs 2 --threads 1 --no-plots -q --out " + out.string();
  const auto r = run_flexmem(args);
  INFO(r.output);
  REQUIRE(r.code == 0);
  for (const char* seed : {"seed-1", "seed-2"}) {
    CHECK(slurp(out / seed / "case.toml").find(std::string("seed = ") + (seed[5] == '1' ? "1" : "2")) != std::string::npos);
    for (const char* b : {"rigid", "ball"}) CHECK(std::filesystem::exists(out / seed / b / "history.csv"));
  }
  Table groups = read_csv(out / "ensemble.csv");
  REQUIRE_FALSE(groups.empty());
  // The mean at every grid strain is the average of the two seeds' own histories there (read back independently).
  int checked = 0;
  for (auto& row : groups) {
    CHECK(row["runs"] == "2");
    const double e = std::stod(row["axial_strain"]);
    const std::string b = row["group"];
    const double q1 = history_q_at(out / "seed-1" / b, e), q2 = history_q_at(out / "seed-2" / b, e);
    CHECK(std::stod(row["q_mean_Pa"]) == Approx(0.5 * (q1 + q2)).epsilon(1e-6).margin(1e-3));
    // Two runs: standard error = |q1 - q2| / 2.
    CHECK(std::stod(row["q_se_Pa"]) == Approx(0.5 * std::abs(q1 - q2)).epsilon(1e-6).margin(1e-3));
    ++checked;
  }
  CHECK(checked >= 4);
  Table diffs = read_csv(out / "ensemble_differences.csv");
  REQUIRE_FALSE(diffs.empty());
  CHECK(diffs.front()["pair"] == "ball-rigid");

  // Again: nothing runs (the checkpoints stay untouched), the statistics are the same.
  const auto stamp = std::filesystem::last_write_time(out / "seed-1" / "ball" / "checkpoint.h5");
  const std::string before = slurp(out / "ensemble.csv");
  const auto again = run_flexmem(args.substr(0, args.find(" -q")) + " --out " + out.string());
  INFO(again.output);
  REQUIRE(again.code == 0);
  CHECK(again.output.find("2 seeds finished before, 0 to run") != std::string::npos);
  CHECK(std::filesystem::last_write_time(out / "seed-1" / "ball" / "checkpoint.h5") == stamp);
  CHECK(slurp(out / "ensemble.csv") == before);

  // Bad seed ranges and job counts: exit 1 naming the value; what finished stays as it was.
  for (const auto& [bad, message] : std::vector<std::pair<std::string, std::string>>{
           {"--seeds 3-1", "--seeds 3-1: the range 3-1 runs backwards"},
           {"--seeds 1-two", "'two' is not a seed"},
           {"--seeds 1-2 --jobs 0", "--jobs 0:"},
           {"--jobs 2", "--jobs 2 runs seeds in parallel: give --seeds"}}) {
    const auto e = run_flexmem("compare " + file.string() + " --boundaries rigid,ball " + bad + " --no-plots -q --out " + out.string());
    CHECK(e.code == 1);
    CHECK(e.output.find(message) != std::string::npos);
  }
  // The same folder with another case is refused rather than overwritten; a smaller final strain too.
  for (const char* set : {"test.confining_stress=60e3", "test.final_axial_strain=0.004 --set 'output.snapshot_strains=[0]'"}) {
    const auto other = run_flexmem("compare " + file.string() + " --set " + set + " --boundaries rigid,ball "
                                   "--seeds 1-2 --no-plots -q --out " + out.string());
    INFO(other.output);
    CHECK(other.code == 1);
    CHECK(other.output.find("holds another case") != std::string::npos);
    CHECK(std::filesystem::last_write_time(out / "seed-1" / "ball" / "checkpoint.h5") == stamp);
    CHECK(slurp(out / "ensemble.csv") == before);
  }

  // A larger final strain carries every finished run on from where it stopped: the rows so far stay as they were.
  const std::string history_before = slurp(out / "seed-1" / "ball" / "history.csv");
  std::filesystem::copy(out / "seed-2" / "ball", root / "seed-2-ball-before", std::filesystem::copy_options::recursive);
  const std::string longer_args = "compare " + file.string() + " --set test.final_axial_strain=0.008 --boundaries rigid,ball "
                                  "--seeds 1-2 --jobs 2 --threads 1 --no-plots --out " + out.string();
  const auto longer = run_flexmem(longer_args);
  INFO(longer.output);
  REQUIRE(longer.code == 0);
  CHECK(longer.output.find("0 seeds finished before, 2 to run") != std::string::npos);
  // As if that call had been killed before seed 2's ball run was carried on: its case file already
  // names the longer case, the run still ends at 0.6 %. The same call again carries it on.
  std::filesystem::remove_all(out / "seed-2" / "ball");
  std::filesystem::copy(root / "seed-2-ball-before", out / "seed-2" / "ball", std::filesystem::copy_options::recursive);
  const auto again_longer = run_flexmem(longer_args);
  INFO(again_longer.output);
  REQUIRE(again_longer.code == 0);
  CHECK(again_longer.output.find("1 seeds finished before, 1 to run") != std::string::npos);
  for (const char* seed : {"seed-1", "seed-2"})
    for (const char* b : {"rigid", "ball"}) CHECK(flexmem::testing::history_value_at(out / seed / b, "axial_strain", 0.008) >= 0.0079);
  const std::string history_after = slurp(out / "seed-1" / "ball" / "history.csv");
  CHECK(history_after.size() > history_before.size());
  CHECK(history_after.compare(0, history_before.size(), history_before) == 0);
  CHECK(slurp(out / "seed-1" / "case.toml").find("final_axial_strain = 0.008") != std::string::npos);
  std::filesystem::remove_all(root);
}
