#pragma once
// The OpenMP wait policy of the flexmem command (see wait_policy.cpp).

namespace flexmem::apps {

// Unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set, sets OMP_WAIT_POLICY=passive and
// re-executes the command (same process id, same arguments) so that libgomp, which reads its
// environment once when it is loaded, sees it. Returns (does nothing) if that is not possible.
void apply_wait_policy(char** argv);

}  // namespace flexmem::apps
