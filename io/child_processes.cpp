#include "io/child_processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "core/error.hpp"

namespace flexmem::io {
namespace {

pid_t start(const ChildCommand& c) {
  if (c.prepare) c.prepare();
  std::vector<char*> argv;
  for (const std::string& a : c.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log = c.log.string();
  const pid_t pid = fork();
  if (pid < 0) throw Error(std::string("cannot start ") + c.argv.front() + ": " + std::strerror(errno));
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

constexpr useconds_t poll_interval_us = 50000;  // us: how soon a stop signal reaches the children (50 ms)

}  // namespace

std::vector<int> run_child_processes(const std::vector<ChildCommand>& commands, int jobs,
                                     const std::function<int()>& stop_signal,
                                     const std::function<void(std::size_t, int)>& finished) {
  if (jobs < 1) throw Error("jobs = " + std::to_string(jobs) + ": at least one process must run at a time");
  for (const ChildCommand& c : commands)
    if (c.argv.empty()) throw Error("run_child_processes: a command without an executable");
  std::vector<int> codes(commands.size(), -1);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int forwarded = 0;  // the stop signal, once it has been sent to the running commands
  const auto stopping = [&] {
    const int s = stop_signal ? stop_signal() : 0;
    if (s != 0 && forwarded == 0) {
      forwarded = s;
      for (const auto& [pid, k] : running) kill(pid, s);
    }
    return s != 0;
  };
  while (true) {
    while (static_cast<int>(running.size()) < jobs && next < commands.size() && !stopping()) {
      running[start(commands[next])] = next;
      ++next;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);  // polled: a signal to this process must be passed on promptly
    if (pid == 0) {
      stopping();
      usleep(poll_interval_us);
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("waiting for the child processes: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
    codes[it->second] = code;
    if (finished) finished(it->second, code);
    running.erase(it);
  }
  return codes;
}

}  // namespace flexmem::io
