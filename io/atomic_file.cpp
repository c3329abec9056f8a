#include "io/atomic_file.hpp"

#include <fstream>
#include <random>

#include "core/error.hpp"

namespace flexmem::io {

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  return dir / ("." + path.filename().string() + ".tmp");
}

void ensure_writable_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw Error("cannot create output folder '" + dir.string() + "'" + (ec ? ": " + ec.message() : ""));
  }
  const std::filesystem::path probe = dir / (".flexmem-probe-" + std::to_string(std::random_device{}()));
  {
    std::ofstream stream(probe);
    if (!stream) throw Error("output folder '" + dir.string() + "' is not writable");
  }
  std::filesystem::remove(probe, ec);
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path temporary = temporary_path_for(path);
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw Error("cannot write '" + path.string() + "'");
    stream << content;
    stream.flush();
    if (!stream) {
      std::filesystem::remove(temporary);
      throw Error("cannot write '" + path.string() + "' (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    throw Error("cannot write '" + path.string() + "': " + ec.message());
  }
}

}  // namespace flexmem::io
