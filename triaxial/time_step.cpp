// One step of the specimen and its boundary, and the time step: its choice at the start of a
// stage and its guard while the stable estimate changes.
#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "triaxial/run.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;

void TriaxialRun::advance() { boundary_->step(st_.dt); }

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
    st_.dt = case_.run.timestep_fraction * critical;
  }
  note("time step " + fmt("%.4g", st_.dt) + " s = " + fmt("%.3g", st_.dt / critical) + " x critical estimate " +
       fmt("%.4g", critical) + " s (" + why + ")");
}

void TriaxialRun::guard_time_step() {
  const double critical = critical_time_step();
  if (st_.dt <= 0.9 * critical) return;
  if (case_.run.timestep > 0.0) {
    throw Error(where(case_, "run.timestep") + "run.timestep = " + fmt("%.6g", st_.dt) + " s is above the stable limit: 0.9 x the critical estimate " +
                fmt("%.6g", critical) + " s at step " + std::to_string(sys_->step_count()) + "; use a smaller value or 0 (automatic)");
  }
  st_.dt = case_.run.timestep_fraction * critical;
  note("time step lowered to " + fmt("%.4g", st_.dt) + " s at step " + std::to_string(sys_->step_count()));
}

}  // namespace flexmem::triaxial
