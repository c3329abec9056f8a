#pragma once
// File helpers the tests share: read a whole file, start from an empty scratch folder.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace flexmem::testing {

// The whole content of `path` ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// <temp>/flexmem-test-<name>, removed first so each test starts from nothing.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("flexmem-test-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace flexmem::testing
