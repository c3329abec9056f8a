// The automatic thread count (run.threads = 0): given each step's wall time, the tuner runs a
// trial of every candidate count, keeps the fastest, prefers fewer threads within 3 %, and
// tries again after hold_steps, so a change of speed (another job taking a core) is followed.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "triaxial/thread_count.hpp"

using namespace flexmem::triaxial;

namespace {

// Steps the tuner n times with a wall time per step that depends on the thread count only.
template <class Cost>
void steps(ThreadCountTuner& t, int n, Cost cost) {
  for (int k = 0; k < n; ++k) t.record(cost(t.threads()));
}

const ThreadTrialSettings small{2, 5, 40};  // 2 untimed + 5 timed steps per count, hold 40

}  // namespace

TEST_CASE("thread count: a fixed count is kept and nothing is tried", "[thread_count]") {
  ThreadCountTuner t(3, 16, small);
  CHECK_FALSE(t.automatic());
  steps(t, 100, [](int n) { return 1.0 / n; });
  CHECK(t.threads() == 3);
  CHECK(t.take_usage() == "3 threads 100 steps");
  CHECK_THROWS_AS(ThreadCountTuner(-1, 2), flexmem::Error);
  CHECK_THROWS_AS(ThreadCountTuner(0, 2, ThreadTrialSettings{0, 0, 10}), flexmem::Error);
}

TEST_CASE("thread count: automatic tries available, available / 2, ..., 1 and keeps the fastest", "[thread_count]") {
  // 8 available: candidates 8, 4, 2, 1. Cost per step 1/n + 0.05 n (sync): 8 -> 0.525, 4 -> 0.45,
  // 2 -> 0.6, 1 -> 1.05 (by hand): 4 wins.
  ThreadCountTuner t(0, 8, small);
  REQUIRE(t.automatic());
  CHECK(t.threads() == 8);  // the first trial starts at all available
  auto cost = [](int n) { return 1.0 / n + 0.05 * n; };
  steps(t, 4 * 7, cost);    // four trials of 2 + 5 steps
  CHECK(t.threads() == 4);
  steps(t, 39, cost);
  CHECK(t.threads() == 4);  // held
  CHECK(t.take_usage() == "8 threads 7 steps, 4 threads 46 steps, 2 threads 7 steps, 1 thread 7 steps");
  steps(t, 1, cost);
  CHECK(t.threads() == 8);  // hold over: a new trial from the top
}

TEST_CASE("thread count: fewer threads win within 3 %; a slower second core is followed", "[thread_count]") {
  ThreadCountTuner t(0, 2, small);
  // Two threads 2 % faster than one: one is kept (it leaves a core to others).
  steps(t, 14, [](int n) { return n == 2 ? 0.98 : 1.0; });
  CHECK(t.threads() == 1);
  // The second core frees up: two threads at 0.6 of one. After the hold, the trial finds it.
  auto idle = [](int n) { return n == 2 ? 0.6 : 1.0; };
  steps(t, 40 + 14, idle);
  CHECK(t.threads() == 2);
  // Another job takes a core: two threads now 1.5x slower than one; the next trial switches back.
  auto shared = [](int n) { return n == 2 ? 1.5 : 1.0; };
  steps(t, 40 + 14, shared);
  CHECK(t.threads() == 1);
}

TEST_CASE("thread count: the median of a trial ignores a slow step (a neighbour-list build)", "[thread_count]") {
  ThreadCountTuner t(0, 2, small);
  int k = 0;
  // Two threads at 0.5 per step but one timed step of 100 (a rebuild); one thread at 1.0.
  steps(t, 14, [&](int n) { return n == 2 ? (++k == 4 ? 100.0 : 0.5) : 1.0; });
  CHECK(t.threads() == 2);
  t.restart();  // a new stage: a new trial from the top
  CHECK(t.threads() == 2);
  steps(t, 7, [](int) { return 1.0; });
  CHECK(t.threads() == 1);  // the trial of one thread follows
}
