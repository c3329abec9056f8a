// Shearing: the platens move towards each other at constant speed to the final axial strain,
// with history rows every output.strain_interval and snapshots at output.snapshot_strains.
#include <algorithm>

#include "triaxial/run.hpp"
#include "triaxial/strains.hpp"

namespace flexmem::triaxial {

void TriaxialRun::begin_shear() {
  const double v = case_.test.platen_speed;
  for (int k : {st_.cell.bottom, st_.cell.top}) sys_->plane_wall(k).servo.enabled = false;
  sys_->plane_wall(st_.cell.bottom).velocity = Vec3(0, 0, v);
  sys_->plane_wall(st_.cell.top).velocity = Vec3(0, 0, -v);
  boundary_->enter_stage(TriaxialStage::shear);
  choose_time_step("shearing");
  start_stage(TriaxialStage::shear);
  st_.H0 = top_z() - bottom_z();
  const auto& x = sys_->particles().position;
  record_.shear_start_particles.assign(x.begin(), x.begin() + st_.cell.specimen);
  record_.shear_start_membrane = boundary_->membrane_positions();
  const BoundaryVolumes vol = boundary_->volumes();
  st_.V0 = vol.divergence;
  st_.V0_radial = vol.radial;
  st_.V0_voronoi = voronoi_cells().total;
  st_.next_output = 0.0;
  st_.next_snapshot = 0;
}

bool TriaxialRun::shear() {
  const double final_strain = case_.test.final_axial_strain;
  std::vector<double> snaps = case_.output.snapshot_strains;
  std::sort(snaps.begin(), snaps.end());
  for (;;) {
    if (!poll()) return false;
    const std::int64_t s = sys_->step_count() - st_.stage_start;
    boundary_->before_step(TriaxialStage::shear, s);
    const double strain = triaxial::axial_strain(st_.H0, top_z() - bottom_z());
    const bool last = strain >= final_strain;
    const bool output = strain >= st_.next_output - 1e-12 || last;
    const bool snapshot = st_.next_snapshot < static_cast<int>(snaps.size()) && strain >= snaps[st_.next_snapshot] - 1e-12;
    if (output || snapshot) {
      boundary_->before_row(TriaxialStage::shear);
      if (output) {  // a row is measured only where it is written (a snapshot alone needs none)
        add_row(measure());
        while (st_.next_output <= strain + 1e-12) st_.next_output += case_.output.strain_interval;
      }
      while (st_.next_snapshot < static_cast<int>(snaps.size()) && strain >= snaps[st_.next_snapshot] - 1e-12) {
        record_.snapshots.push_back(take_snapshot(strain));
        ++st_.next_snapshot;
      }
      if (snapshot) write_triaxial_files(options_.out_dir, record_);
      check_escape();
      guard_time_step();
    }
    if (last) break;
    advance();
  }
  start_stage(TriaxialStage::done);
  return true;
}

}  // namespace flexmem::triaxial
