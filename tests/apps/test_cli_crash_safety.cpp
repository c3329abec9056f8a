// A triaxial run stopped at any moment — SIGKILL between history rows or inside a checkpoint
// write, a checkpoint the disk refuses, SIGINT or SIGTERM — continues with `--resume` to a
// history.csv byte for byte that of the run that was never stopped.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/files.hpp"

namespace fs = std::filesystem;
using flexmem::testing::fresh_dir;
using flexmem::testing::slurp;

namespace {

// 266 spheres, rigid wall, 0.6 % axial strain: about half a second. Checkpoints only at stage ends
// (steps 3000 and 8500 and at the end), so where a kill lands decides which one a resume starts from.
constexpr const char* small_case = R"(
[run]
name = "crash-safety"
threads = 1
[test]
boundary = "rigid"
final_axial_strain = 0.006
[specimen]
diameter = 0.024
height = 0.048
radius_min = 2.0e-3
radius_max = 2.4e-3
porosity = 0.45
[consolidation]
stress_tolerance = 0.05
growth_steps = 3000
check_interval = 100
[output]
strain_interval = 0.002
snapshot_strains = [0.0, 0.006]
checkpoint_interval = 0
progress_interval = 0
)";

// How a run is started besides its arguments.
struct Launch {
  std::string kill_in_checkpoint{};  // FLEXMEM_TEST_KILL_IN_CHECKPOINT for this run, "" = unset
  rlim_t file_size_limit = RLIM_INFINITY;
};

// Starts the real binary with `args`, its output going to `log`.
pid_t start(const std::vector<std::string>& args, const fs::path& log, const Launch& launch) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid > 0) return pid;
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(out, 1);
  ::dup2(out, 2);
  if (launch.kill_in_checkpoint.empty()) ::unsetenv("FLEXMEM_TEST_KILL_IN_CHECKPOINT");
  else ::setenv("FLEXMEM_TEST_KILL_IN_CHECKPOINT", launch.kill_in_checkpoint.c_str(), 1);
  if (launch.file_size_limit != RLIM_INFINITY) {
    std::signal(SIGXFSZ, SIG_IGN);  // stays ignored across exec: write() fails with EFBIG instead
    const rlimit limit{launch.file_size_limit, launch.file_size_limit};
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  std::vector<char*> argv{const_cast<char*>(FLEXMEM_BINARY)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(FLEXMEM_BINARY, argv.data());
  ::_exit(127);
}

struct Ended {
  int exit_code = -1;  // -1 if killed by a signal
  int signal = 0;
};

Ended wait_for(pid_t pid) {
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, WIFSIGNALED(status) ? WTERMSIG(status) : 0};
}

Ended run(const std::vector<std::string>& args, const fs::path& log, const Launch& launch = {}) {
  return wait_for(start(args, log, launch));
}

std::vector<std::string> fresh_run(const fs::path& root, const fs::path& dir) {
  return {"triaxial", (root / "case.toml").string(), "--no-plots", "-q", "--threads", "1", "--out", dir.string()};
}
std::vector<std::string> resume(const fs::path& dir) { return {"triaxial", "--resume", dir.string(), "--no-plots", "-q"}; }

std::size_t lines_in(const fs::path& file) {
  const std::string text = slurp(file);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Sends `signal` once `dir` has a checkpoint and history.csv has `lines` lines (header included).
Ended signal_at(const std::vector<std::string>& args, const fs::path& dir, std::size_t lines, int signal, const fs::path& log) {
  const pid_t pid = start(args, log, {});
  for (;;) {
    if (fs::exists(dir / "checkpoint.h5") && lines_in(dir / "history.csv") >= lines) break;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL("the run ended before history.csv had " << lines << " lines");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, signal);
  return wait_for(pid);
}

// The folder with the case file and the uninterrupted run's history.csv.
struct Reference {
  fs::path root;
  std::string history;
  std::size_t lines = 0;
};

Reference reference(const std::string& name) {
  Reference r;
  r.root = fresh_dir(name);
  fs::create_directories(r.root);
  std::ofstream(r.root / "case.toml") << small_case;
  REQUIRE(run(fresh_run(r.root, r.root / "whole"), r.root / "whole.log").exit_code == 0);
  r.history = slurp(r.root / "whole" / "history.csv");
  r.lines = lines_in(r.root / "whole" / "history.csv");
  REQUIRE(r.lines > 80);
  return r;
}

// The step after the first history row of `stage` in the uninterrupted run: the checkpoint that
// ends `stage` is the first one at or after it.
std::string step_within(const Reference& r, const std::string& stage) {
  const std::size_t at = r.history.find("\n" + stage + ",");
  REQUIRE(at != std::string::npos);
  return std::to_string(std::stol(r.history.substr(at + stage.size() + 2)) + 1);
}

bool is_prefix(const std::string& part, const std::string& whole) { return whole.compare(0, part.size(), part) == 0; }

std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().front() == '.') names.push_back(entry.path().filename().string());
  return names;
}

}  // namespace

TEST_CASE("crash safety: SIGKILL between history rows, then --resume gives the uninterrupted history", "[apps][crash]") {
  const Reference ref = reference("crash-sigkill");
  // At the first row (before any stage has ended: the run's opening checkpoint), early and late
  // in consolidation, after the first row of shearing.
  for (const std::size_t lines : {std::size_t{2}, ref.lines / 2, ref.lines - 8, ref.lines - 3}) {
    const fs::path dir = ref.root / ("killed-at-" + std::to_string(lines));
    const Ended killed = signal_at(fresh_run(ref.root, dir), dir, lines, SIGKILL, dir.string() + ".log");
    CHECK(killed.signal == SIGKILL);
    CHECK(is_prefix(slurp(dir / "history.csv"), ref.history));  // every row written so far is kept as it was
    REQUIRE(run(resume(dir), dir.string() + "-resume.log").exit_code == 0);
    CHECK(slurp(dir / "history.csv") == ref.history);
  }
  fs::remove_all(ref.root);
}

TEST_CASE("crash safety: killed inside a checkpoint write, the previous checkpoint resumes", "[apps][crash]") {
  const Reference ref = reference("crash-in-checkpoint");
  // The checkpoint that ends consolidation (the one after generation is kept), and the last one of the run.
  for (const char* stage : {"consolidate", "shear"}) {
    const fs::path dir = ref.root / (std::string("killed-in-checkpoint-after-") + stage);
    const Ended killed = run(fresh_run(ref.root, dir), dir.string() + ".log", {.kill_in_checkpoint = step_within(ref, stage)});
    CHECK(killed.signal == SIGKILL);
    CHECK(temporaries_in(dir).size() == 1);  // the half-written checkpoint, never read
    REQUIRE(run(resume(dir), dir.string() + "-resume.log").exit_code == 0);
    CHECK(slurp(dir / "history.csv") == ref.history);
    CHECK(temporaries_in(dir).empty());  // the next checkpoint removed it
  }
  fs::remove_all(ref.root);
}

TEST_CASE("crash safety: a checkpoint the disk refuses keeps the previous one and stops the run", "[apps][crash]") {
  const Reference ref = reference("crash-disk-full");
  const fs::path dir = ref.root / "disk-full";
  std::vector<std::string> args = fresh_run(ref.root, dir);
  args.insert(args.end(), {"--stop-after-steps", "4000"});
  REQUIRE(run(args, dir.string() + "-first.log").exit_code == 1);  // interrupted: checkpoint at step 4000
  const std::string previous = slurp(dir / "checkpoint.h5");

  // Files may not grow past that checkpoint's size: the next one, with more history, cannot be written.
  const Ended refused = run(resume(dir), dir.string() + "-refused.log", {.file_size_limit = previous.size()});
  CHECK(refused.exit_code == 1);
  const std::string message = slurp(dir.string() + "-refused.log");
  CHECK_THAT(message, Catch::Contains((dir / "checkpoint.h5").string()) && Catch::Contains(std::strerror(EFBIG)));
  CHECK(slurp(dir / "checkpoint.h5") == previous);
  CHECK(temporaries_in(dir).empty());

  REQUIRE(run(resume(dir), dir.string() + "-resume.log").exit_code == 0);
  CHECK(slurp(dir / "history.csv") == ref.history);
  fs::remove_all(ref.root);
}

TEST_CASE("crash safety: SIGINT and SIGTERM write a checkpoint and stop, --resume finishes the run", "[apps][crash]") {
  const Reference ref = reference("crash-sigint-sigterm");
  for (const int signal : {SIGINT, SIGTERM}) {
    const fs::path dir = ref.root / ("signal-" + std::to_string(signal));
    const Ended stopped = signal_at(fresh_run(ref.root, dir), dir, ref.lines / 2, signal, dir.string() + ".log");
    CHECK(stopped.exit_code == 1);
    CHECK_THAT(slurp(dir.string() + ".log"), Catch::Contains("--resume " + dir.string()));
    REQUIRE(run(resume(dir), dir.string() + "-resume.log").exit_code == 0);
    CHECK(slurp(dir / "history.csv") == ref.history);
  }
  fs::remove_all(ref.root);
}
