// Child processes of `flexmem compare --seeds`: at most `jobs` at once, each command's exit status
// returned, and a command's `prepare` (its folder and case file) runs only if it starts, so a
// stopped run of many seeds leaves no folder behind for the seeds it never started.
#include <catch2/catch.hpp>
#include <filesystem>
#include <chrono>
#include <csignal>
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
  const std::vector<int> codes = run_child_processes(commands, 1, [&] { return finished >= 3 ? SIGTERM : 0; },
                                                     [&](std::size_t, int) { ++finished; });
  REQUIRE(codes.size() == 6);
  for (int k = 0; k < 3; ++k) CHECK(codes[k] == k);  // each found the case file its prepare wrote
  for (int k = 3; k < 6; ++k) {
    CHECK(codes[k] == -1);  // never started
    CHECK_FALSE(std::filesystem::exists(dir / ("seed-" + std::to_string(k))));
  }
}

TEST_CASE("child processes: the stop signal is passed on to the running commands once", "[child_processes]") {
  // As `kill <pid of compare --seeds>` (this process alone, not its process group): each running
  // command gets the signal and ends by its own trap (exit 7); the one not yet started never starts.
  const auto dir = flexmem::testing::fresh_dir("child-processes-signal");
  std::filesystem::create_directories(dir);
  std::vector<ChildCommand> commands;
  for (int k = 0; k < 3; ++k)
    commands.push_back({{"/bin/sh", "-c", "trap 'exit 7' TERM; echo up > " + (dir / ("up-" + std::to_string(k))).string() + "; while :; do sleep 0.05; done"},
                        dir / ("log-" + std::to_string(k)), nullptr});
  const auto both_up = [&] { return std::filesystem::exists(dir / "up-0") && std::filesystem::exists(dir / "up-1"); };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> codes = run_child_processes(commands, 2, [&] { return both_up() ? SIGTERM : 0; }, nullptr);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(codes.size() == 3);
  CHECK(codes[0] == 7);
  CHECK(codes[1] == 7);
  CHECK(codes[2] == -1);
  CHECK(seconds < 20.0);  // not a timing test: without the signal the commands would never end
}
