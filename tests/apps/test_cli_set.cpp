// `--set key=value` on the case-driven commands and the verification commands: the resolved case
// shows the override, and a bad override fails before any output folder exists.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tests/support/files.hpp"
#include "tests/support/run_flexmem.hpp"

using flexmem::testing::fresh_dir;
using flexmem::testing::run_flexmem;
using flexmem::testing::slurp;

namespace {
bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  return at == std::string::npos ? 0.0 : std::stod(json.substr(at + key.size() + 4));
}
}  // namespace

TEST_CASE("cli --set: triaxial prints the overridden case, also with a case file after the option", "[apps][set]") {
  const std::string cases = std::string(FLEXMEM_SOURCE_DIR) + "/cases/";
  const auto r = run_flexmem("triaxial --set membrane.thickness=0.6e-3 --set test.boundary=fem " + cases + "M1.toml --print-case");
  REQUIRE(r.code == 0);
  CHECK(contains(r.output, "thickness = 0.0006"));
  CHECK(contains(r.output, "boundary = \"fem\""));
  CHECK(contains(r.output, "name = \"M1\""));  // the rest of the file still applies
}

TEST_CASE("cli --set: a bad override exits 1 naming key and value and leaves no run folder", "[apps][set]") {
  const auto dir = fresh_dir("cli-set-bad");
  for (const std::string& command : {std::string("triaxial --quick"), std::string("compare --quick --boundaries rigid")}) {
    auto r = run_flexmem(command + " --set membrane.thicknes=1e-3 --no-plots -q --out " + dir.string());
    CHECK(r.code == 1);
    CHECK(contains(r.output, "--set membrane.thicknes=1e-3: unknown key 'membrane.thicknes'"));
    r = run_flexmem(command + " --set test.confining_stress=high --no-plots -q --out " + dir.string());
    CHECK(r.code == 1);
    CHECK(contains(r.output, "--set test.confining_stress=high: 'high' is not a TOML value"));
    CHECK_FALSE(std::filesystem::exists(dir));
  }
  const auto r = run_flexmem("triaxial --resume " + std::string(FLEXMEM_SOURCE_DIR) + " --set run.seed=2");
  CHECK(r.code == 1);
  CHECK(contains(r.output, "--set"));
}

TEST_CASE("cli --set: verify and convergence take the verification keys", "[apps][set]") {
  const auto dir = fresh_dir("cli-set-verify");
  // Tension of a membrane cylinder: elongation F H / (2 pi R E t); doubling t halves it.
  auto r = run_flexmem("verify --model fem --ratio 10 --set thickness=0.6e-3 --out " + (dir / "thick").string());
  REQUIRE(r.code == 0);
  const std::string summary = slurp(dir / "thick" / "summary.json");
  CHECK(json_number(summary, "thickness") == 0.6e-3);
  REQUIRE(run_flexmem("verify --model fem --ratio 10 --out " + (dir / "thin").string()).code == 0);
  // The stiffness (and the ring springs, k = E t) scale with t, so the linear solve's elongation halves exactly.
  CHECK(json_number(slurp(dir / "thin" / "summary.json"), "numeric") / json_number(summary, "numeric") == Approx(2.0).epsilon(1e-9));
  r = run_flexmem("verify --set thickness=-1 --out " + (dir / "bad").string());
  CHECK(r.code == 1);
  CHECK(contains(r.output, "--set thickness=-1: thickness = -1 m is outside (0, 10]"));
  CHECK_FALSE(std::filesystem::exists(dir / "bad"));
  r = run_flexmem("convergence --ratios 10 --models fem --no-plot --set youngs=2.5e6 --out " + (dir / "conv").string());
  REQUIRE(r.code == 0);
  CHECK(contains(slurp(dir / "conv" / "study_case.txt"), "youngs = 2500000"));
  r = run_flexmem("convergence --ratios 10 --set model=fem --no-plot --out " + (dir / "conv-bad").string());
  CHECK(r.code == 1);
  CHECK(contains(r.output, "--models"));
  std::filesystem::remove_all(dir);
}
