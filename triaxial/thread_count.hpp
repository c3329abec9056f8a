#pragma once
// The thread count of a run with run.threads = 0: of all available, available / 2, ..., 1 the
// one that steps fastest, found by timing a short window of steps at each and checked again
// every hold_steps. Results do not depend on the thread count, so only the speed changes. On a
// small system, or with a core taken by another job, one thread can beat two (each parallel
// region wakes sleeping threads); this keeps the run at the faster count. Bookkeeping only:
// the caller applies threads() and reports each step's wall time.
#include <cstdint>
#include <string>
#include <vector>

namespace flexmem::triaxial {

struct ThreadTrialSettings {
  int settle_steps = 8;   // steps after a change of count that are not timed (threads wake, caches refill)
  int trial_steps = 64;   // timed steps per count in a trial; their median is the count's cost
  int hold_steps = 4096;  // steps at the chosen count before the next trial
};

class ThreadCountTuner {
 public:
  // fixed > 0: always `fixed` threads, nothing timed; fixed = 0: chooses among available, available / 2, ..., 1.
  ThreadCountTuner(int fixed, int available, ThreadTrialSettings settings = {});

  int threads() const { return candidates_[current_]; }  // for the next step
  void record(double seconds);              // wall time of the step just run at threads()
  bool automatic() const { return candidates_.size() > 1; }
  // A new trial from the next step (a new stage: another mix of work).
  void restart() {
    if (automatic()) start_trial(0);
  }
  // "2 threads 1200 steps, 1 thread 64 steps" since the last call (counts with steps only, most
  // threads first), and those counts set to zero.
  std::string take_usage();

 private:
  void start_trial(std::size_t k);
  void choose();

  ThreadTrialSettings settings_;
  std::vector<int> candidates_;     // descending
  std::vector<double> cost_;        // s per step, median of the last trial, per candidate
  std::vector<double> samples_;     // the running trial's timed steps
  std::vector<std::int64_t> steps_; // per candidate, steps run at it
  std::size_t trial_ = 0;           // candidate under trial
  bool holding_ = false;
  std::size_t current_ = 0;         // candidate stepping now
  std::int64_t phase_steps_ = 0;    // steps in the current trial or hold
};

}  // namespace flexmem::triaxial
