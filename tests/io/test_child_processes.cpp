// Child processes of `flexmem compare --seeds`: at most `jobs` at once, each command's exit status
// returned, and a command's `prepare` (its folder and case file) runs only if it starts, so a
// stopped run of many seeds leaves no folder behind for the seeds it never started.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "io/child_processes.hpp"
#include "tests/support/files.hpp"

using namespace flexmem::io;

TEST_CASE("child processes: exit statuses in order; prepare runs for the started commands only", "[child_processes]") {
  const auto dir = flexmem::testing::fresh_dir("child-processes");
  std::vector<ChildCommand> commands;
  for (int k = 0; k < 6; ++k) {
    const std::filesystem::path folder = dir / ("seed-" + std::to_string(k));
    commands.push_back({{"/bin/sh", "-c", "test -f " + (folder / "case.toml").string() + " && exit " + std::to_string(k)},
                        dir / ("log-" + std::to_string(k)),
                        [folder] {
                          std::filesystem::create_directories(folder);
                          std::ofstream(folder / "case.toml") << "x\n";
                        }});
  }
  int finished = 0;
  // One at a time; stop asked before each start: after three have ended nothing more starts.
  const std::vector<int> codes = run_child_processes(commands, 1, [&] { return finished >= 3; },
                                                     [&](std::size_t, int) { ++finished; });
  REQUIRE(codes.size() == 6);
  for (int k = 0; k < 3; ++k) CHECK(codes[k] == k);  // each found the case file its prepare wrote
  for (int k = 3; k < 6; ++k) {
    CHECK(codes[k] == -1);  // never started
    CHECK_FALSE(std::filesystem::exists(dir / ("seed-" + std::to_string(k))));
  }
}
