// Atomic writes: a file is replaced whole or not at all; a writer that throws, or a disk that
// refuses the bytes (a file size limit: write() fails with EFBIG), leaves the previous file and
// no temporary, and the error names the file and the system error.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/append_file.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;
using flexmem::testing::fresh_dir;
using flexmem::testing::slurp;

namespace {

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Runs `body` in a child process whose files cannot grow past `limit` bytes (SIGXFSZ ignored, so
// write() fails with EFBIG); returns the message of the flexmem::Error it threw, "" if none.
std::string error_with_file_size_limit(rlim_t limit, const std::function<void()>& body) {
  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &r);
    std::string message;
    try {
      body();
    } catch (const flexmem::Error& e) {
      message = e.what();
    }
    [[maybe_unused]] const ssize_t n = ::write(pipe_fds[1], message.data(), message.size());
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  CHECK(WIFEXITED(status));
  return message;
}

}  // namespace

TEST_CASE("atomic file: a write replaces the target whole and leaves no temporary", "[io]") {
  const fs::path dir = fresh_dir("atomic-replace");
  flexmem::io::ensure_writable_directory(dir / "sub");
  const fs::path target = dir / "sub" / "a.txt";
  flexmem::io::write_file_atomically(target, "first\n");
  flexmem::io::write_file_atomically(target, "second, longer\n");
  CHECK(slurp(target) == "second, longer\n");
  CHECK(names_in(dir / "sub") == std::vector<std::string>{"a.txt"});
  CHECK_THROWS_AS(flexmem::io::ensure_writable_directory("/proc/flexmem-no"), flexmem::Error);
  fs::remove_all(dir);
}

TEST_CASE("atomic file: a writer that throws keeps the previous file, and the error names it", "[io]") {
  const fs::path dir = fresh_dir("atomic-throw");
  fs::create_directories(dir);
  const fs::path target = dir / "result.h5";
  flexmem::io::write_file_atomically(target, "previous");
  try {
    flexmem::io::write_h5_atomically(target, [](flexmem::io::H5File& f) {
      f.write("half", std::vector<double>(1000, 1.0));
      throw flexmem::Error("the solver gave up");
    });
    FAIL("no error");
  } catch (const flexmem::Error& e) {
    CHECK_THAT(e.what(), Catch::Contains(target.string()) && Catch::Contains("the solver gave up"));
  }
  CHECK(slurp(target) == "previous");
  CHECK(names_in(dir) == std::vector<std::string>{"result.h5"});

  // A folder that does not exist: the system error is named with the path.
  const fs::path nowhere = dir / "missing" / "b.txt";
  CHECK_THROWS_WITH(flexmem::io::write_file_atomically(nowhere, "x"),
                    Catch::Contains(nowhere.string()) && Catch::Contains(std::strerror(ENOENT)));
  fs::remove_all(dir);
}

TEST_CASE("atomic file: a full disk keeps the previous file (text and HDF5, close checked)", "[io]") {
  const fs::path dir = fresh_dir("atomic-efbig");
  fs::create_directories(dir);
  const fs::path text = dir / "profile.csv", h5 = dir / "checkpoint.h5";
  flexmem::io::write_file_atomically(text, "old text");
  flexmem::io::write_h5_atomically(h5, [](flexmem::io::H5File& f) { f.write("x", std::vector<double>{1, 2, 3}); });
  const std::string old_h5 = slurp(h5);
  const std::string too_large = std::strerror(EFBIG);

  // 64 kB is far above either old file, far below the 800 kB written now.
  const std::string text_error = error_with_file_size_limit(64 << 10, [&] {
    flexmem::io::write_file_atomically(text, std::string(800 << 10, 'x'));
  });
  CHECK_THAT(text_error, Catch::Contains(text.string()) && Catch::Contains(too_large));
  const std::string h5_error = error_with_file_size_limit(64 << 10, [&] {
    flexmem::io::write_h5_atomically(h5, [](flexmem::io::H5File& f) { f.write("x", std::vector<double>(100000, 2.0)); });
  });
  CHECK_THAT(h5_error, Catch::Contains(h5.string()) && Catch::Contains(too_large));
  CHECK(slurp(text) == "old text");
  CHECK(slurp(h5) == old_h5);
  CHECK(names_in(dir) == std::vector<std::string>{"checkpoint.h5", "profile.csv"});

  // An HDF5 file written in place reports the failure at close() (the destructor could not).
  const std::string close_error = error_with_file_size_limit(4 << 10, [&] {
    flexmem::io::H5File f = flexmem::io::H5File::create((dir / "direct.h5").string());
    for (int k = 0; k < 20; ++k) f.write("d" + std::to_string(k), std::vector<double>(100, 1.0));
    f.close();
  });
  CHECK_THAT(close_error, Catch::Contains("direct.h5") && Catch::Contains(too_large));

  // An append that does not fit names the file too.
  const std::string append_error = error_with_file_size_limit(64 << 10, [&] {
    flexmem::io::AppendFile(text).append(std::string(800 << 10, 'y'));
  });
  CHECK_THAT(append_error, Catch::Contains(text.string()) && Catch::Contains(too_large));
  fs::remove_all(dir);
}

TEST_CASE("atomic file: a temporary left by a killed process goes at the next write", "[io]") {
  const fs::path dir = fresh_dir("atomic-stale");
  fs::create_directories(dir);
  const pid_t dead = ::fork();  // a process id that no longer runs
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale = ".history.csv." + std::to_string(dead) + ".AbC123";
  const std::string alive = ".history.csv." + std::to_string(::getppid()) + ".XyZ789";  // its writer still runs
  const std::string other = ".history.csv.old." + std::to_string(dead) + ".AbC123";    // another file's
  for (const std::string& name : {stale, alive, other}) flexmem::io::write_file_atomically(dir / name, "partial");
  flexmem::io::write_file_atomically(dir / "history.csv", "rows\n");
  const std::vector<std::string> names = names_in(dir);
  CHECK(std::find(names.begin(), names.end(), stale) == names.end());
  CHECK(std::find(names.begin(), names.end(), alive) != names.end());
  CHECK(std::find(names.begin(), names.end(), other) != names.end());
  CHECK(slurp(dir / "history.csv") == "rows\n");
  fs::remove_all(dir);
}
