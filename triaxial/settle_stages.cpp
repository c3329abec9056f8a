// install: the boundary as installed (a membrane held fixed), the specimen settles against it.
// release: the boundary released (pressure on), the platens' servo brings sigma_1 to sigma_3
// (the cell pressure on the cap), settle. Then shearing.
#include <algorithm>
#include <cmath>

#include "triaxial/run.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;

bool TriaxialRun::settle() {
  const auto& sp = case_.settle;
  for (;;) {
    if (!poll()) return false;
    const std::int64_t s = sys_->step_count() - st_.stage_start;
    const bool release = st_.stage == TriaxialStage::release;
    boundary_->before_step(st_.stage, s);
    if (s % case_.consolidation.check_interval == 0) {
      boundary_->before_row(st_.stage);
      guard_time_step();
      const HistoryRow row = measure();
      add_row(row);
      check_escape();
      const double target = case_.test.confining_stress;
      const double axial_error = release ? std::max(std::abs(row.wall_stress_top - target), std::abs(row.wall_stress_bottom - target)) / target : 0.0;
      if (s >= sp.min_steps && row.unbalanced_ratio <= sp.unbalanced_force_ratio && axial_error <= sp.stress_tolerance) break;
      if (s >= sp.max_steps) {
        note(std::string("warning: stage ") + stage_name(st_.stage) + " stopped at settle.max_steps = " +
             std::to_string(sp.max_steps) + " with unbalanced ratio " + fmt("%.3g", row.unbalanced_ratio) + " (target " +
             fmt("%.3g", sp.unbalanced_force_ratio) + ")" + (release ? ", platen stress error " + fmt("%.3g", axial_error) : ""));
        break;
      }
    }
    advance();
  }
  if (st_.stage == TriaxialStage::install) {
    const HistoryRow row = measure();
    if (row.coordination < 2.0) {
      note("warning: the specimen lost its contact network when the membrane replaced the wall (coordination " +
           fmt("%.2f", row.coordination) + "): it is too loose to stand; lower specimen.consolidation_friction for a denser specimen");
    }
    for (int k : {st_.cell.bottom, st_.cell.top}) sys_->plane_wall(k).servo = servo();
    boundary_->enter_stage(TriaxialStage::release);
    start_stage(TriaxialStage::release);
  } else {
    begin_shear();
  }
  return true;
}

}  // namespace flexmem::triaxial
