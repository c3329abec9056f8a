#pragma once
// SIGINT/SIGTERM during a long run: the handler only raises a flag; the time loop polls it,
// writes a checkpoint and returns. (A signal handler can reach nothing but a static flag,
// hence the one piece of file-level state here.)
namespace flexmem::triaxial {

class StopSignalGuard {
 public:
  StopSignalGuard();   // installs the handlers and clears the flag
  ~StopSignalGuard();  // restores the previous handlers
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;
  static bool stop_requested();
  static int signal_number();  // the signal received, 0 if none

 private:
  void (*previous_int_)(int) = nullptr;
  void (*previous_term_)(int) = nullptr;
};

}  // namespace flexmem::triaxial
