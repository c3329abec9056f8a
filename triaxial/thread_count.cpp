#include "triaxial/thread_count.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace flexmem::triaxial {

ThreadCountTuner::ThreadCountTuner(int fixed, int available, ThreadTrialSettings settings) : settings_(settings) {
  if (fixed < 0) throw Error("thread count " + std::to_string(fixed) + ": must be >= 0 (0 = automatic)");
  if (settings_.settle_steps < 0 || settings_.trial_steps < 1 || settings_.hold_steps < 1)
    throw Error("thread trial: settle_steps >= 0, trial_steps >= 1 and hold_steps >= 1 needed");
  if (fixed > 0) {
    candidates_ = {fixed};
  } else {
    for (int n = std::max(1, available); n > 1; n /= 2) candidates_.push_back(n);
    candidates_.push_back(1);
  }
  cost_.assign(candidates_.size(), 0.0);
  steps_.assign(candidates_.size(), 0);
  current_ = 0;
  holding_ = !automatic();
  samples_.reserve(static_cast<std::size_t>(settings_.trial_steps));
}

void ThreadCountTuner::start_trial(std::size_t k) {
  trial_ = k;
  holding_ = false;
  current_ = k;
  samples_.clear();
  phase_steps_ = 0;
}

// The fastest count; a count with fewer threads within 3 % of it wins (it leaves cores to others).
void ThreadCountTuner::choose() {
  const double best = *std::min_element(cost_.begin(), cost_.end());
  std::size_t pick = 0;
  for (std::size_t k = 0; k < cost_.size(); ++k)
    if (cost_[k] <= 1.03 * best) pick = k;  // candidates descend: the last within 3 % has the fewest threads
  current_ = pick;
  holding_ = true;
  phase_steps_ = 0;
}

void ThreadCountTuner::record(double seconds) {
  ++steps_[current_];
  if (!automatic()) return;
  ++phase_steps_;
  if (holding_) {
    if (phase_steps_ >= settings_.hold_steps) start_trial(0);
    return;
  }
  if (phase_steps_ <= settings_.settle_steps) return;
  samples_.push_back(seconds);
  if (static_cast<int>(samples_.size()) < settings_.trial_steps) return;
  auto mid = samples_.begin() + static_cast<std::ptrdiff_t>(samples_.size() / 2);
  std::nth_element(samples_.begin(), mid, samples_.end());
  cost_[trial_] = *mid;
  if (trial_ + 1 < candidates_.size())
    start_trial(trial_ + 1);
  else
    choose();
}

std::string ThreadCountTuner::take_usage() {
  std::string s;
  for (std::size_t k = 0; k < candidates_.size(); ++k) {
    if (steps_[k] == 0) continue;
    if (!s.empty()) s += ", ";
    s += std::to_string(candidates_[k]) + (candidates_[k] == 1 ? " thread " : " threads ") + std::to_string(steps_[k]) + " steps";
    steps_[k] = 0;
  }
  return s;
}

}  // namespace flexmem::triaxial
