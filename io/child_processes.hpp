#pragma once
// Runs commands as child processes, at most N at a time, each writing its stdout and stderr to a
// log file: the ensemble runs of `flexmem compare --seeds`, one flexmem process per seed.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flexmem::io {

struct ChildCommand {
  std::vector<std::string> argv;  // argv[0]: the executable's path (no PATH search)
  std::filesystem::path log;      // stdout + stderr, appended
  std::function<void()> prepare;  // if set: run in this process just before the command starts (its folder, input files)
};

// Starts the commands in order, at most `jobs` at once, and waits for all that started.
// `stop_signal` is asked before each start and while waiting: once it returns a signal number (not
// 0) no further command starts and each running command is sent that signal once, so that a signal
// sent to this process alone (not to its process group, as Ctrl-C is) stops them too; they are
// waited for. `finished(i, code)` is called as command i ends. Returns per command its exit status,
// 128 + signal if killed, -1 if it never started. Throws flexmem::Error if jobs < 1 or a process
// cannot be created.
std::vector<int> run_child_processes(const std::vector<ChildCommand>& commands, int jobs,
                                     const std::function<int()>& stop_signal,
                                     const std::function<void(std::size_t, int)>& finished);

}  // namespace flexmem::io
