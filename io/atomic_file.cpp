#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>

#include "core/error.hpp"

namespace flexmem::io {
namespace {

namespace fs = std::filesystem;

// `what` and the system error of the call that just failed.
std::string with_errno(const std::string& what) { return what + ": " + std::strerror(errno); }

[[noreturn]] void fail(const fs::path& target, const std::string& why) {
  throw Error("cannot write '" + target.string() + "': " + why);
}

fs::path folder_of(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

std::string temporary_prefix(const fs::path& target) { return "." + target.filename().string() + "."; }

// Removes the temporary at scope exit unless it was renamed to the target.
struct PendingTemporary {
  std::string path;
  int fd = -1;
  bool renamed = false;
  ~PendingTemporary() {
    if (fd >= 0) ::close(fd);
    if (!renamed) ::unlink(path.c_str());
  }
};

// Without this the rename itself may be lost on a power cut.
void sync_folder(const fs::path& target) {
  const int fd = ::open(folder_of(target).c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) fail(target, with_errno("cannot open its folder to sync it"));
  // EINVAL: a file system that cannot sync folders (some network mounts); the rename stands.
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const std::string why = synced ? "" : with_errno("cannot sync its folder");
  ::close(fd);
  if (!synced) fail(target, why);
}

// A temporary ".<name>.<pid>.XXXXXX" of `target` whose process no longer runs (killed while writing).
bool is_stale_temporary(const std::string& file_name, const std::string& prefix) {
  if (file_name.rfind(prefix, 0) != 0) return false;
  const std::string rest = file_name.substr(prefix.size());
  const std::size_t dot = rest.find('.');
  if (dot == std::string::npos || rest.size() != dot + 7) return false;
  char* end = nullptr;
  const long pid = std::strtol(rest.c_str(), &end, 10);
  if (end != rest.c_str() + dot || pid <= 0 || pid == ::getpid()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// Like mkstemp, but with mode 0666 less the umask, as the target would get from an ordinary open.
PendingTemporary create_temporary(const fs::path& target) {
  static constexpr char letters[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device random;
  std::uniform_int_distribution<std::size_t> pick(0, sizeof letters - 2);
  const std::string stem = (folder_of(target) / (temporary_prefix(target) + std::to_string(::getpid()) + ".")).string();
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string path = stem;
    for (int k = 0; k < 6; ++k) path += letters[pick(random)];
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return PendingTemporary{path, fd};
    if (errno != EEXIST) break;
  }
  fail(target, with_errno("cannot create a temporary file beside it"));
}

void remove_stale_temporaries(const fs::path& target) {
  const std::string prefix = temporary_prefix(target);
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder_of(target), ec)) {
    if (is_stale_temporary(entry.path().filename().string(), prefix)) fs::remove(entry.path(), ec);
  }
}

}  // namespace

void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(with_errno("write"));
    if (n == 0) throw Error("write: no byte written");
    done += static_cast<std::size_t>(n);
  }
}

void write_atomically(const fs::path& target, const std::function<void(const TemporaryFile&)>& fill) {
  PendingTemporary pending = create_temporary(target);
  try {
    fill(TemporaryFile{pending.path, pending.fd});
  } catch (const Error& e) {
    fail(target, e.what());
  }
  if (::fsync(pending.fd) != 0) fail(target, with_errno("fsync"));
  const int fd = pending.fd;
  pending.fd = -1;
  if (::close(fd) != 0) fail(target, with_errno("close"));
  if (::rename(pending.path.c_str(), target.c_str()) != 0) fail(target, with_errno("rename"));
  pending.renamed = true;
  sync_folder(target);
  remove_stale_temporaries(target);
}

void write_file_atomically(const fs::path& target, const std::string& content) {
  write_atomically(target, [&](const TemporaryFile& t) { write_all(t.fd, content); });
}

void ensure_writable_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw Error("cannot create output folder '" + dir.string() + "'" + (ec ? ": " + ec.message() : ""));
  }
  const fs::path probe = dir / (".flexmem-probe-" + std::to_string(std::random_device{}()));
  {
    std::ofstream stream(probe);
    if (!stream) throw Error("output folder '" + dir.string() + "' is not writable");
  }
  fs::remove(probe, ec);
}

}  // namespace flexmem::io
