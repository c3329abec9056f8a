// CLI contract of `flexmem stiffness`, `verify` and `convergence`: exit codes, messages, outputs.
#include <catch2/catch.hpp>

#include "tests/support/run_flexmem.hpp"
#include "tests/support/files.hpp"
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using flexmem::testing::fresh_dir;
using flexmem::testing::slurp;

namespace {

using Run = flexmem::testing::CliResult;
Run run(const std::string& args) { return flexmem::testing::run_flexmem(args); }


}  // namespace

TEST_CASE("flexmem stiffness prints Kn, Ks (Eq. 25) and the lattice check, --json", "[apps][stiffness]") {
  const Run text = run("stiffness --youngs 1.25e6 --poisson 0.2 --thickness 6e-4");
  REQUIRE(text.code == 0);
  CHECK(text.output.find("541.26") != std::string::npos);  // Table 2 (t = 0.6 mm, see docs/paper_errata.md)
  CHECK(text.output.find("180.42") != std::string::npos);
  const Run json = run("stiffness --youngs 1.25e6 --poisson 0.2 --thickness 3e-4 --json");
  REQUIRE(json.code == 0);
  CHECK(json.output.rfind("{\"normal_stiffness\": 270.6329", 0) == 0);
  CHECK(json.output.find("\"shear_stiffness\": 90.2109") != std::string::npos);
  // Area-term model: Kn = 2 E t / (sqrt(3) (1 + nu)) = 360.844 N/m, kA = E t (3 nu - 1) / (2 (1 - nu^2)) = -78.125 N/m
  // for E = 1.25 MPa, t = 0.3 mm, nu = 0.2 (by hand).
  CHECK(json.output.find("\"area_model_normal_stiffness\": 360.84") != std::string::npos);
  CHECK(json.output.find("\"area_stiffness\": -78.125") != std::string::npos);
  // nu = 0.49: no pair-only lattice, the area model still matches plane stress.
  const Run latex = run("stiffness --poisson 0.49");
  REQUIRE(latex.code == 0);
  CHECK(latex.output.find("not possible") != std::string::npos);
  CHECK(latex.output.find("(round-off: equivalent)") != std::string::npos);
}

TEST_CASE("flexmem stiffness / verify reject bad input with exit 1 or 2 and a clear message", "[apps][verify]") {
  Run r = run("stiffness --poisson 0.5");
  CHECK(r.code == 1);
  CHECK(r.output.find("poisson = 0.5") != std::string::npos);
  CHECK(r.output.find("(-1, 0.5)") != std::string::npos);
  r = run("stiffness --youngs -5");
  CHECK(r.code == 1);
  CHECK(r.output.find("youngs") != std::string::npos);
  CHECK(run("stiffness --thickness 0").code == 1);
  CHECK(run("stiffness --poisson abc").code == 2);

  const auto dir = fresh_dir("flexmem_cli_verify_bad");
  CHECK(run("verify --load twist --out " + dir.string()).code == 2);
  r = run("verify --model ball --poisson 0.45 --area-term off --ratio 8 --out " + dir.string());
  CHECK(r.code == 1);
  CHECK(r.output.find("area-term = off with poisson = 0.45") != std::string::npos);
  r = run("verify --model fem --area-term on --ratio 8 --out " + dir.string());
  CHECK(r.code == 1);
  CHECK(r.output.find("only the ball model takes an area term") != std::string::npos);
  CHECK(run("verify --model fem --force -1 --ratio 8 --out " + dir.string()).code == 1);
  CHECK(run("verify --model fem --youngs 0 --ratio 8 --out " + dir.string()).code == 1);
  CHECK(run("verify --model fem --mesh /nonexistent.msh --out " + dir.string()).code == 1);
  CHECK(!std::filesystem::exists(dir / "summary.json"));
  r = run("verify --model fem --ratio 8 --out /proc/flexmem-cannot-write");
  CHECK(r.code == 1);
  CHECK(r.output.find("/proc/flexmem-cannot-write") != std::string::npos);
  // A file that is not a cylinder mesh.
  const auto bogus = std::filesystem::temp_directory_path() / "flexmem_cli_bogus.msh";
  std::ofstream(bogus) << "not a mesh\n";
  CHECK(run("verify --model fem --mesh " + bogus.string() + " --out " + dir.string()).code == 1);
  CHECK(!std::filesystem::exists(dir / "summary.json"));
  std::filesystem::remove(bogus);
}

TEST_CASE("flexmem verify writes summary.json, profile.csv, result.h5 and result.xdmf", "[apps][verify]") {
  const auto dir = fresh_dir("flexmem_cli_verify_ok");
  const Run r = run("verify --load pressure --model ball --ratio 8 --out " + dir.string());
  REQUIRE(r.code == 0);
  CHECK(r.output.find("rel. error") != std::string::npos);
  for (const char* f : {"summary.json", "profile.csv", "result.h5", "result.xdmf"}) CHECK(std::filesystem::exists(dir / f));
  std::filesystem::remove_all(dir);
}

TEST_CASE("flexmem convergence --quick writes convergence.csv with the documented header", "[apps][convergence]") {
  const auto dir = fresh_dir("flexmem_cli_convergence");
  const Run r = run("convergence --quick --out " + dir.string());
  REQUIRE(r.code == 0);
  std::ifstream in(dir / "convergence.csv");
  std::string header;
  std::getline(in, header);
  CHECK(header == "ratio,actual_ratio,nodes,model,load,numeric,analytic,rel_error,analytic_nominal,rel_error_nominal,seconds,"
                 "poisson,area_term,lateral_rel_error");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  CHECK(rows == 6);  // 3 ratios x (ball, fem)
  CHECK(std::filesystem::exists(dir / "convergence.png"));
  CHECK(run("convergence --models ball,plate --out " + dir.string()).code == 2);
  std::filesystem::remove_all(dir);
}
