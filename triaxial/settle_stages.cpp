// install: the boundary as installed (a membrane held fixed), the specimen settles against it.
// release: the boundary released (pressure on), the platens' servo brings sigma_1 to sigma_3
// (the cell pressure on the cap), settle. Then shearing.
#include <algorithm>
#include <cmath>
#include <limits>

#include "triaxial/fabric.hpp"
#include "triaxial/run.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;

// The criteria of a settle stage on one history row; release (the boundary free, the platens on their
// servo) also waits for sigma_1 and the measured sigma_3 to reach the applied one, the volume to stop
// changing and the free membrane nodes to balance, so every boundary starts shearing settled.
TriaxialRun::SettleState TriaxialRun::settle_state(const HistoryRow& row, bool release) const {
  const auto& sp = case_.settle;
  const double target = case_.test.confining_stress;
  SettleState out;
  out.converged = row.unbalanced_ratio <= sp.unbalanced_force_ratio;
  out.text = "unbalanced ratio " + fmt("%.3g", row.unbalanced_ratio) + " (target " + fmt("%.3g", sp.unbalanced_force_ratio) + ")";
  if (!release) {
    out.converged = out.converged && boundary_->installed(row);
    out.text += ", cylinder stress " + fmt("%.5g", row.wall_stress_lateral) + " Pa, measured sigma_3 " + fmt("%.5g", row.sigma3_measured) + " Pa";
    return out;
  }
  const double axial = std::max(std::abs(row.wall_stress_top - target), std::abs(row.wall_stress_bottom - target)) / target;
  const double lateral = std::abs(row.sigma3_measured - target) / target;
  // |d eps_v / dt| over the last settle.rate_steps, in units of the shearing rate 2 v / H.
  double rate = std::numeric_limits<double>::infinity();
  for (auto it = record_.history.rbegin(); it != record_.history.rend() && it->stage == row.stage; ++it) {
    if (row.step - it->step < static_cast<double>(sp.rate_steps) || !(row.time > it->time)) continue;
    const double eps_dot = std::abs(std::log(it->volume_divergence / row.volume_divergence)) / (row.time - it->time);
    rate = eps_dot / (2.0 * case_.test.platen_speed / row.height);
    break;
  }
  out.converged = out.converged && axial <= sp.stress_tolerance && lateral <= sp.sigma3_tolerance && rate <= sp.volume_rate &&
                  row.membrane_unbalanced_ratio <= sp.membrane_unbalanced_ratio;
  out.text += ", platen stress error " + fmt("%.3g", axial) + " (" + fmt("%.3g", sp.stress_tolerance) + "), measured sigma_3 error " +
              fmt("%.3g", lateral) + " (" + fmt("%.3g", sp.sigma3_tolerance) + "), volume rate " + fmt("%.3g", rate) +
              " of the shearing rate (" + fmt("%.3g", sp.volume_rate) + "), membrane unbalanced ratio " +
              fmt("%.3g", row.membrane_unbalanced_ratio) + " (" + fmt("%.3g", sp.membrane_unbalanced_ratio) + ")";
  return out;
}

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
      const SettleState now = settle_state(row, release);
      if (s >= sp.min_steps && now.converged) {
        if (release) note("release converged after " + std::to_string(s) + " steps: " + now.text);
        break;
      }
      if (s >= sp.max_steps) {
        note(std::string("warning: stage ") + stage_name(st_.stage) + " stopped at settle.max_steps = " +
             std::to_string(sp.max_steps) + " before converging: " + now.text);
        break;
      }
    }
    advance();
  }
  if (st_.stage == TriaxialStage::install) {
    // The coordination only (a whole row would tessellate the specimen for nothing).
    const double coordination = triaxial::coordination_number(contact_sets(sys_->contacts()).pairs, st_.cell.specimen).mean;
    if (coordination < 2.0) {
      note("warning: the specimen lost its contact network when the membrane replaced the wall (coordination " +
           fmt("%.2f", coordination) + "): it is too loose to stand; lower specimen.consolidation_friction for a denser specimen");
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
