#pragma once
// The figures are drawn by Python scripts in scripts/ (Debian's /usr/bin/python3 with numpy,
// h5py, matplotlib). This finds a script and runs it.
#include <filesystem>
#include <string>
#include <vector>

namespace flexmem::io {

// `relative` (e.g. "cases/T1-ball.toml") under the working directory or
// above it, the folders above the executable (build trees), or the source tree this was built
// from; empty if none.
std::filesystem::path find_project_file(const std::filesystem::path& relative);

// scripts/<name> from $FLEXMEM_SCRIPTS_DIR, the working directory or above it, the folders
// above the executable (build trees), or the source tree this was built from; empty if none.
std::filesystem::path find_plot_script(const std::string& name);

// Runs /usr/bin/python3 scripts/<name> args... (stdout discarded); throws flexmem::Error
// naming the command if the script is missing or fails.
void run_plot_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace flexmem::io
