// One step of the specimen and its boundary (at the automatic thread count), and the time step: its choice at the start of a
// stage and its guard while the stable estimate changes.
#include <algorithm>
#include <string>

#include <omp.h>

#include "core/error.hpp"
#include "triaxial/run.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;

namespace {
constexpr double guard_margin = 0.9;  // the step stays below this fraction of the estimate
constexpr double guard_refit = 0.8;   // at most this fraction after lowering, clear of the margin
}  // namespace

// The estimate changes where the neighbour list does (pairs enter the skin as contacts form), and
// the engine checks the step at its next rebuild: guard after every rebuild, so that check passes.
void TriaxialRun::advance() {
  if (threads_.automatic() && threads_.threads() != omp_get_max_threads()) omp_set_num_threads(threads_.threads());
  const Clock::time_point start = Clock::now();
  boundary_->step(st_.dt);
  const double seconds = seconds_since(start);
  threads_.record(seconds);
  stage_step_seconds_ += seconds;
  if (sys_->neighbour_builds() != guarded_builds_) guard_time_step();
}

void TriaxialRun::choose_time_step(const std::string& why) {
  const double critical = critical_time_step();
  if (case_.run.timestep > 0.0) {
    if (case_.run.timestep > critical) {
      throw Error(where(case_, "run.timestep") + "run.timestep = " + fmt("%.6g", case_.run.timestep) +
                  " s is above the stable limit " + fmt("%.6g", critical) + " s (" + why +
                  "); use a smaller value or 0 (automatic)");
    }
    st_.dt = case_.run.timestep;
  } else {
    st_.dt = resolved_timestep_fraction(case_.run) * critical;
  }
  note("time step " + fmt("%.4g", st_.dt) + " s = " + fmt("%.3g", st_.dt / critical) + " x critical estimate " +
       fmt("%.4g", critical) + " s (" + why + ")");
}

void TriaxialRun::guard_time_step() {
  guarded_builds_ = sys_->neighbour_builds();
  const double critical = critical_time_step();
  if (st_.dt <= guard_margin * critical) return;
  if (case_.run.timestep > 0.0) {
    throw Error(where(case_, "run.timestep") + "run.timestep = " + fmt("%.6g", st_.dt) + " s is above the stable limit: " + fmt("%.2g", guard_margin) + " x the critical estimate " +
                fmt("%.6g", critical) + " s at step " + std::to_string(sys_->step_count()) + "; use a smaller value or 0 (automatic)");
  }
  st_.dt = std::min(resolved_timestep_fraction(case_.run), guard_refit) * critical;
  note("time step lowered to " + fmt("%.4g", st_.dt) + " s at step " + std::to_string(sys_->step_count()) + " (critical estimate " +
       fmt("%.4g", critical) + " s)");
}

}  // namespace flexmem::triaxial
