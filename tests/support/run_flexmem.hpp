#pragma once
// Runs the real `flexmem` binary (or any command line) with arguments, capturing exit code and combined output.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace flexmem::testing {

struct CliResult {
  int code = -1;  // exit status, -1 if the process did not exit normally
  std::string output;
};

// Any shell command line (e.g. snakemake in a workflow folder), stdout and stderr together.
inline CliResult run_shell(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) result.output += buffer;
  const int status = pclose(pipe);
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline CliResult run_flexmem(const std::string& arguments) { return run_shell(std::string(FLEXMEM_BINARY) + " " + arguments); }

}  // namespace flexmem::testing
