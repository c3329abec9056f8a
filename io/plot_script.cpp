#include "io/plot_script.hpp"

#include <cstdlib>

#include "core/error.hpp"

namespace flexmem::io {

namespace {
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::filesystem::path find_project_file(const std::filesystem::path& relative) {
  std::vector<std::filesystem::path> roots;
  std::error_code ec;
  for (auto dir = std::filesystem::current_path(ec); !ec && !dir.empty(); dir = dir.parent_path()) {
    roots.push_back(dir);
    if (dir == dir.parent_path()) break;
  }
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  for (int up = 0; !ec && up < 4 && exe.has_parent_path(); ++up) roots.push_back(exe = exe.parent_path());
  roots.push_back(std::filesystem::path(__FILE__).parent_path().parent_path());  // the source tree
  for (const auto& root : roots)
    if (std::filesystem::exists(root / relative, ec)) return root / relative;
  return {};
}

std::filesystem::path find_plot_script(const std::string& name) {
  if (const char* env = std::getenv("FLEXMEM_SCRIPTS_DIR")) {
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::path(env) / name, ec)) return std::filesystem::path(env) / name;
  }
  return find_project_file(std::filesystem::path("scripts") / name);
}

void run_plot_script(const std::string& name, const std::vector<std::string>& args) {
  const std::filesystem::path script = find_plot_script(name);
  if (script.empty()) throw Error("plot script scripts/" + name + " not found (set FLEXMEM_SCRIPTS_DIR to the scripts folder)");
  std::string command = "/usr/bin/python3 " + quoted(script.string());
  for (const std::string& a : args) command += " " + quoted(a);
  command += " > /dev/null";
  if (std::system(command.c_str()) != 0)
    throw Error("plotting failed (needs /usr/bin/python3 with numpy, h5py and matplotlib): " + command);
}

}  // namespace flexmem::io
