// `flexmem triaxial`: the resolved case, errors naming the key and line, exit codes.
#include <catch2/catch.hpp>

#include "tests/support/run_flexmem.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using flexmem::testing::run_flexmem;
using Result = flexmem::testing::CliResult;

TEST_CASE("cli triaxial: --print-case echoes every key of a paper case", "[apps][triaxial]") {
  const Result r = run_flexmem("triaxial " FLEXMEM_SOURCE_DIR "/cases/T2-rigid.toml --print-case");
  CHECK(r.code == 0);
  CHECK(r.output.find("boundary = \"rigid\"") != std::string::npos);
  CHECK(r.output.find("confining_stress = 100000") != std::string::npos);
  CHECK(r.output.find("[membrane]") != std::string::npos);
  const Result quick = run_flexmem("triaxial --quick --print-case");
  CHECK(quick.code == 0);
  CHECK(quick.output.find("final_axial_strain = 0.03") != std::string::npos);
}

TEST_CASE("cli triaxial: a bad key exits 1 naming file, line and key", "[apps][triaxial]") {
  const auto path = std::filesystem::temp_directory_path() / "flexmem-cli-bad-case.toml";
  {
    std::ofstream f(path);
    f << "[test]\nconfining_stress = 50e3\n\n[membrane]\nthickness = -0.3e-3\n";
  }
  const Result r = run_flexmem("triaxial " + path.string() + " --print-case");
  CHECK(r.code == 1);
  CHECK(r.output.find(path.string() + ":5:") != std::string::npos);
  CHECK(r.output.find("membrane.thickness") != std::string::npos);
  CHECK(run_flexmem("triaxial --no-such-flag").code == 2);
  CHECK(run_flexmem("triaxial --resume /nonexistent-flexmem-dir").code == 2);  // CLI11 ExistingDirectory
  std::filesystem::remove(path);
}
