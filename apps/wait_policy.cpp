// A waiting OpenMP thread of the flexmem command sleeps at once (OMP_WAIT_POLICY=passive):
// libgomp's default spins for milliseconds (GOMP_SPINCOUNT 300000), which on a shared machine
// takes the cores the working threads and other jobs need. On W1 at 2 threads on a loaded
// 2-core machine the default took 3.6x the wall time of a spin count of 10 000, and that 2.8x the
// wall time of passive waits (bench/README.md), so the command sleeps.
#include "apps/wait_policy.hpp"

#include <unistd.h>

#include <cstdlib>

namespace flexmem::apps {

void apply_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure: carry on with the default policy
  unsetenv("OMP_WAIT_POLICY");
}

}  // namespace flexmem::apps
