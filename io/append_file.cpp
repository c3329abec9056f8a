#include "io/append_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace flexmem::io {

AppendFile::AppendFile(std::filesystem::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw Error("cannot append to '" + path_.string() + "': " + std::strerror(errno));
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);  // every append already reached the kernel: nothing left to report
}

void AppendFile::append(const std::string& text) {
  try {
    write_all(fd_, text);
  } catch (const Error& e) {
    throw Error("cannot append to '" + path_.string() + "': " + e.what());
  }
}

}  // namespace flexmem::io
