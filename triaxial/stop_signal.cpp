#include "triaxial/stop_signal.hpp"

#include <csignal>

namespace flexmem::triaxial {

namespace {
volatile std::sig_atomic_t received = 0;  // written only by the handler (async-signal-safe)
extern "C" void on_signal(int s) { received = s; }
}  // namespace

StopSignalGuard::StopSignalGuard() {
  received = 0;
  previous_int_ = std::signal(SIGINT, on_signal);
  previous_term_ = std::signal(SIGTERM, on_signal);
}

StopSignalGuard::~StopSignalGuard() {
  std::signal(SIGINT, previous_int_ == SIG_ERR ? SIG_DFL : previous_int_);
  std::signal(SIGTERM, previous_term_ == SIG_ERR ? SIG_DFL : previous_term_);
}

bool StopSignalGuard::stop_requested() { return received != 0; }
int StopSignalGuard::signal_number() { return static_cast<int>(received); }

}  // namespace flexmem::triaxial
