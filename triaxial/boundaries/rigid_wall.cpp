#include "triaxial/boundaries/rigid_wall.hpp"

#include <cmath>

#include "triaxial/run_detail.hpp"

namespace flexmem::triaxial {

Installation RigidWall::install() {
  Installation in;
  in.settles = ctx_.c.settle.rigid_stage;
  in.time_step_reason = "rigid wall, settling at the shearing friction";
  in.description = "rigid wall: install and release stages at the shearing friction before shearing (settle.rigid_stage)";
  return in;
}

// The cylinder servo never stopped; its contact height and the platen areas follow the platens.
// In shear it follows the specimen's radial expansion, with an integral term against the lag.
void RigidWall::enter_stage(TriaxialStage stage) {
  update_wall_geometry(ctx_.dem, ctx_.cell);
  if (stage != TriaxialStage::shear) return;
  dem::Servo& servo = ctx_.dem.cylinder_wall(ctx_.cell.cylinder).servo;
  servo.integral_steps = ctx_.c.walls.cylinder_servo_integral_steps;
  servo.integral_speed = 0.0;
}

void RigidWall::before_step(TriaxialStage, std::int64_t stage_step) {
  if (stage_step % ctx_.c.consolidation.check_interval == 0) update_wall_geometry(ctx_.dem, ctx_.cell);
}

void RigidWall::before_row(TriaxialStage) { update_wall_geometry(ctx_.dem, ctx_.cell); }

BoundaryVolumes RigidWall::volumes() const {
  const double r = wall_radius(ctx_.dem, ctx_.cell);
  const double a = M_PI * r * r;
  const double h = top_z(ctx_.dem, ctx_.cell) - bottom_z(ctx_.dem, ctx_.cell);
  return {a * h, a * h, a};
}

double RigidWall::section_area() const {
  const double r = wall_radius(ctx_.dem, ctx_.cell);
  return M_PI * r * r;
}

VoronoiVolume RigidWall::voronoi_cells(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                                       const CoreRegion& core) const {
  const RigidCylinder wall{wall_radius(ctx_.dem, ctx_.cell)};
  return voronoi_volume(centres, radii, bottom_z(ctx_.dem, ctx_.cell), top_z(ctx_.dem, ctx_.cell), wall, core, false,
                        ctx_.dem.threads());
}

MembraneAxialForce RigidWall::axial_contact_force(double) const {
  if (ctx_.c.walls.cylinder_friction == 0.0) return {0.0, 0.0};
  return {triaxial_detail::nan, triaxial_detail::nan};
}

double RigidWall::sigma3_measured(const BoundaryVolumes&, double) const {
  dem::DemSystem& d = ctx_.dem;
  const int k = ctx_.cell.cylinder;
  return d.cylinder_wall(k).enabled ? d.cylinder_wall_load(k).stress : triaxial_detail::nan;
}

}  // namespace flexmem::triaxial
