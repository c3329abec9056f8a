// `flexmem compare`: one consolidated specimen, one row per boundary, continuing where it stopped.
#include <catch2/catch.hpp>

#include "tests/support/run_flexmem.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using flexmem::testing::run_flexmem;

namespace {
std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}
}  // namespace

TEST_CASE("cli compare: rigid boundary on the quick case writes compare.csv and continues", "[apps][compare]") {
  const auto dir = std::filesystem::temp_directory_path() / "flexmem-cli-compare";
  std::filesystem::remove_all(dir);
  const std::string args = "compare --quick --boundaries rigid --threads 1 --no-plots -q --out " + dir.string();
  const auto r = run_flexmem(args);
  REQUIRE(r.code == 0);
  CHECK(std::filesystem::exists(dir / "consolidated" / "checkpoint.h5"));
  CHECK(std::filesystem::exists(dir / "rigid" / "history.csv"));
  const auto csv = lines_of(dir / "compare.csv");
  REQUIRE(csv.size() == 2);
  CHECK(csv[0].rfind("boundary,peak_q_Pa,", 0) == 0);
  CHECK(csv[1].rfind("rigid,", 0) == 0);
  // The quick case shears to 3 %: the final axial strain column reads 0.03 (to the output spacing).
  std::stringstream row(csv[1]);
  std::vector<std::string> cells;
  for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
  REQUIRE(cells.size() == 11);
  CHECK(std::stod(cells[3]) == Approx(0.03).margin(0.002));
  CHECK(std::stod(cells[1]) >= std::stod(cells[4]));  // peak q >= final q

  // Again: everything is finished, so it is read back and the table is the same.
  const auto again = run_flexmem(args);
  REQUIRE(again.code == 0);
  const auto csv2 = lines_of(dir / "compare.csv");
  REQUIRE(csv2.size() == 2);
  CHECK(csv2[1].substr(0, csv2[1].rfind(',', csv2[1].rfind(',') - 1)) == csv[1].substr(0, csv[1].rfind(',', csv[1].rfind(',') - 1)));
  std::filesystem::remove_all(dir);
}

TEST_CASE("cli compare: an unknown boundary exits 1 naming it", "[apps][compare]") {
  const auto r = run_flexmem("compare --quick --boundaries rigid,shell --no-plots -q --out " +
                             (std::filesystem::temp_directory_path() / "flexmem-cli-compare-bad").string());
  CHECK(r.code == 1);
  CHECK(r.output.find("'shell'") != std::string::npos);
  CHECK(r.output.find("rigid, ball, fem") != std::string::npos);
}

TEST_CASE("cli compare: a key of another boundary's model exits 1 naming the boundary and the key", "[apps][compare]") {
  // The area term belongs to the ball membrane; plate bending (FEM membrane) is handed to the FEM boundary alone.
  const auto dir = std::filesystem::temp_directory_path() / "flexmem-cli-compare-keys";
  std::filesystem::remove_all(dir);
  const auto r = run_flexmem("compare --quick --boundaries ball,fem --set membrane.area_term=on --no-plots -q --out " + dir.string());
  CHECK(r.code == 1);
  CHECK(r.output.find("comparison's fem boundary") != std::string::npos);
  CHECK(r.output.find("membrane.area_term") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir));
}
