// The command line: exit codes and messages for `flexmem mesh` and the top level.
#include <catch2/catch.hpp>

#include "tests/support/run_flexmem.hpp"

#include <filesystem>
#include <string>

using flexmem::testing::run_flexmem;
using Result = flexmem::testing::CliResult;

namespace {
Result run(const std::string& arguments) { return run_flexmem(arguments); }
}  // namespace

TEST_CASE("cli: help and version exit 0", "[apps]") {
  CHECK(run("--help").code == 0);
  CHECK(run("mesh --help").code == 0);
  const Result version = run("--version");
  CHECK(version.code == 0);
  CHECK(version.output.find("flexmem") != std::string::npos);
}

TEST_CASE("cli: usage errors exit 2 with one line", "[apps]") {
  const Result unknown = run("mesh --no-such-option");
  CHECK(unknown.code == 2);
  CHECK(unknown.output.find("usage error") != std::string::npos);
  CHECK(run("").code == 2);
  CHECK(run("mesh --ratio 30 --ball-radius 0.001").code == 2);  // mutually exclusive
  CHECK(run("mesh --kind triangles").code == 2);
}

TEST_CASE("cli: runtime errors exit 1 naming the value, no partial file", "[apps]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flexmem-cli-mesh";
  std::filesystem::create_directories(dir);
  const Result negative = run("mesh --radius -0.01 -o " + (dir / "a.msh").string());
  CHECK(negative.code == 1);
  CHECK(negative.output.find("radius = -0.01") != std::string::npos);
  const Result few = run("mesh --ratio 1.2 -o " + (dir / "b.msh").string());
  CHECK(few.code == 1);
  CHECK(few.output.find("at least 6") != std::string::npos);
  CHECK(run("mesh -o /proc/flexmem/x.msh").code == 1);
  CHECK(!std::filesystem::exists(dir / "a.msh"));
  CHECK(!std::filesystem::exists(dir / "b.msh"));
  const Result ok = run("mesh --ratio 10 -o " + (dir / "c.msh").string());
  CHECK(ok.code == 0);
  CHECK(ok.output.find("balls per ring 31") != std::string::npos);  // round(pi * 10) = 31
  CHECK(std::filesystem::exists(dir / "c.msh"));
  std::filesystem::remove_all(dir);
}
