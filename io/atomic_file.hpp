#pragma once
// Output files appear whole or not at all. Every writer goes through write_atomically: the content
// goes to a unique temporary ".<name>.<pid>.XXXXXX" in the target's folder, is synced to disk and
// renamed over the target, then the folder is synced. On any failure the temporary is removed and
// the previous file is left untouched. A temporary left by a killed process is removed by the next
// successful write of the same target.
#include <filesystem>
#include <functional>
#include <string>

namespace flexmem::io {

// The temporary being written: an empty file created for this call, open as `fd`.
struct TemporaryFile {
  std::filesystem::path path;
  int fd = -1;
};

// Calls `fill` to write the content (by `fd`, or by opening `path` and closing it again), then
// commits it to `target`. Throws flexmem::Error naming `target` and the cause (the system error,
// or the message `fill` threw) if anything fails; `target` then stays as it was.
void write_atomically(const std::filesystem::path& target, const std::function<void(const TemporaryFile&)>& fill);

// write_atomically for a file whose whole content is `content`.
void write_file_atomically(const std::filesystem::path& target, const std::string& content);

// Writes all of `bytes` to `fd`, retrying short writes; throws flexmem::Error("write: <strerror>").
void write_all(int fd, const std::string& bytes);

// Creates `dir` (and parents) or throws flexmem::Error if it cannot be created or written.
void ensure_writable_directory(const std::filesystem::path& dir);

}  // namespace flexmem::io
