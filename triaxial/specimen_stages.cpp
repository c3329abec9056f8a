// The specimen: placement at reduced radii, radius expansion, servo consolidation to sigma_3 in the
// rigid cell, then its lateral boundary.
#include "triaxial/run.hpp"

#include <algorithm>
#include <cmath>

#include "triaxial/specimen_generation.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;
using dem::Vec3;

void TriaxialRun::start_fresh() {
  dem::DemConfig config;
  config.threads = static_cast<int>(case_.run.threads);
  config.implicit_dashpots = case_.run.dashpots == "implicit";
  sys_ = std::make_unique<dem::DemSystem>(config);
  const SpecimenParameters& s = case_.specimen;
  const double wall_radius = 0.5 * s.diameter;

  dem::Material grain;
  grain.density = s.density;
  grain.local_damping = s.local_damping;
  TriaxialCell& cell = st_.cell;
  cell.mat_specimen = sys_->add_material(grain);
  cell.mat_platen = sys_->add_material(dem::Material{});
  cell.mat_cylinder = sys_->add_material(dem::Material{});
  set_specimen_friction(preparation_friction(s));
  sys_->set_contact(cell.mat_platen, cell.mat_specimen, wall_contact(preparation_platen_friction(case_.walls)));
  sys_->set_contact(cell.mat_cylinder, cell.mat_specimen, wall_contact(case_.walls.cylinder_friction));
  cell.mat_membrane = add_membrane_material(*sys_, case_, cell);

  // Random sequential addition at reduced radii (solid fraction <= 0.25), then radius expansion.
  triaxial::SeededRandom rng(static_cast<std::uint64_t>(case_.run.seed));
  const int n = static_cast<int>(resolved_particle_count(s));
  st_.final_radius = triaxial::sample_radii(n, s.radius_min, s.radius_max, rng);
  const double solid = 1.0 - generation_porosity(s);
  st_.growth_scale = std::min(1.0, std::cbrt(0.25 / solid));
  std::vector<double> placed(st_.final_radius);
  for (double& r : placed) r *= st_.growth_scale;
  const auto x = triaxial::place_in_cylinder(placed, wall_radius, 0.0, s.height, rng);
  for (int i = 0; i < n; ++i) sys_->add_particle(x[i], placed[i], cell.mat_specimen);
  cell.specimen = n;

  dem::PlaneWall bottom, top;
  bottom.point = Vec3::Zero();
  bottom.normal = Vec3::UnitZ();
  top.point = Vec3(0, 0, s.height);
  top.normal = -Vec3::UnitZ();
  bottom.material = top.material = cell.mat_platen;
  bottom.area = top.area = M_PI * wall_radius * wall_radius;
  cell.bottom = sys_->add_plane_wall(bottom);
  cell.top = sys_->add_plane_wall(top);
  dem::CylinderWall cylinder;
  cylinder.radius = wall_radius;
  cylinder.height = s.height;
  cylinder.material = cell.mat_cylinder;
  cell.cylinder = sys_->add_cylinder_wall(cylinder);
  boundary_ = make_consolidation_cell(boundary_context());

  // Generation time step from the smallest placed sphere with a bound of 16 springs per dof.
  const double m = 4.0 / 3.0 * M_PI * std::pow(s.radius_min * st_.growth_scale, 3) * s.density;
  const double k = std::max(s.normal_stiffness, s.shear_stiffness) * 16.0;
  st_.dt = resolved_timestep_fraction(case_.run) * std::min(std::sqrt(2.0 * m / k), std::sqrt(0.8 * m / (16.0 * std::max(s.shear_stiffness, 1e-300))));
  if (case_.run.timestep > 0.0) st_.dt = case_.run.timestep;
  st_.stage = TriaxialStage::generate;
  st_.stage_start = 0;
  note("specimen: " + std::to_string(n) + " spheres, radius " + fmt("%.4g", s.radius_min) + "-" + fmt("%.4g", s.radius_max) +
       " m, generation porosity " + fmt("%.4f", generation_porosity(s)) + ", placed at " + fmt("%.3f", st_.growth_scale) +
       " x radius, grown over " + std::to_string(case_.consolidation.growth_steps) + " steps");
}

dem::LinearContactParams TriaxialRun::specimen_contact(double friction) const {
  const SpecimenParameters& s = case_.specimen;
  return linear_law(s.normal_stiffness, s.shear_stiffness, friction, s.damping_ratio);
}

dem::LinearContactParams TriaxialRun::wall_contact(double friction) const {
  const WallParameters& w = case_.walls;
  return linear_law(w.normal_stiffness, w.shear_stiffness, friction, w.damping_ratio);
}

bool TriaxialRun::generate() {
  const std::int64_t growth = case_.consolidation.growth_steps;
  for (;;) {
    if (!poll()) return false;
    const std::int64_t s = sys_->step_count() - st_.stage_start;
    if (s % case_.consolidation.check_interval == 0) {
      add_row(measure());
      guard_time_step();
    }
    if (s % update_interval == 0 || s >= growth) set_growth(growth > 0 ? std::min(1.0, double(s) / growth) : 1.0);
    if (s >= growth) break;
    advance();
  }
  begin_consolidation();
  return true;
}

void TriaxialRun::set_growth(double fraction) {
  dem::Particles& p = sys_->particles();
  const double scale = st_.growth_scale + (1.0 - st_.growth_scale) * fraction;
  for (int i = 0; i < st_.cell.specimen; ++i) {
    const double r = st_.final_radius[i] * scale;
    if (r == p.radius[i]) continue;
    p.radius[i] = r;
    p.mass[i] = 4.0 / 3.0 * M_PI * r * r * r * case_.specimen.density;
    p.inertia[i] = 0.4 * p.mass[i] * r * r;
  }
  // Grown in full: a fresh list, from which the next stage's step estimate counts its candidates.
  if (fraction >= 1.0)
    sys_->invalidate_neighbours();
  else
    sys_->radii_changed();
}

void TriaxialRun::begin_consolidation() {
  for (int k : {st_.cell.bottom, st_.cell.top}) {
    dem::PlaneWall& w = sys_->plane_wall(k);
    w.servo = servo();
  }
  sys_->cylinder_wall(st_.cell.cylinder).servo = servo();
  update_wall_geometry(*sys_, st_.cell);
  choose_time_step("specimen at full size");
  start_stage(TriaxialStage::consolidate);
}

dem::Servo TriaxialRun::servo() const {
  dem::Servo s;
  s.enabled = true;
  s.target_stress = case_.test.confining_stress;
  s.relaxation = case_.consolidation.servo_relaxation;
  s.max_velocity = case_.consolidation.servo_max_velocity;
  return s;
}

bool TriaxialRun::consolidate() {
  const auto& cc = case_.consolidation;
  for (;;) {
    if (!poll()) return false;
    const std::int64_t s = sys_->step_count() - st_.stage_start;
    if (s % cc.check_interval == 0) {
      update_wall_geometry(*sys_, st_.cell);
      guard_time_step();
      const HistoryRow row = measure();
      add_row(row);
      const double target = case_.test.confining_stress;
      const double worst = std::max({std::abs(row.wall_stress_top - target), std::abs(row.wall_stress_bottom - target),
                                     std::abs(row.wall_stress_lateral - target)}) / target;
      if (s > 0 && worst <= cc.stress_tolerance && row.unbalanced_ratio <= cc.unbalanced_force_ratio) {
        st_.consolidated_porosity = row.porosity;
        st_.consolidated_coordination = row.coordination;
        st_.cell.consolidated_area = cell_area();
        note("consolidated after " + std::to_string(s) + " steps: wall stresses " + fmt("%.5g", row.wall_stress_top) + ", " +
             fmt("%.5g", row.wall_stress_bottom) + ", " + fmt("%.5g", row.wall_stress_lateral) + " Pa, porosity " +
             fmt("%.4f", row.porosity) + ", coordination " + fmt("%.3f", row.coordination) + " (mechanical " +
             fmt("%.3f", row.coordination_mechanical) + "), unbalanced ratio " + fmt("%.3g", row.unbalanced_ratio));
        break;
      }
      if (s >= cc.max_steps) {
        throw Error(where(case_, "consolidation.max_steps") + "the specimen did not reach sigma_3 = " + fmt("%.6g", target) +
                    " Pa within consolidation.max_steps = " + std::to_string(cc.max_steps) + " steps: wall stresses " +
                    fmt("%.5g", row.wall_stress_top) + ", " + fmt("%.5g", row.wall_stress_bottom) + ", " +
                    fmt("%.5g", row.wall_stress_lateral) + " Pa (tolerance " + fmt("%.3g", cc.stress_tolerance) +
                    "), unbalanced ratio " + fmt("%.3g", row.unbalanced_ratio) + " (target " +
                    fmt("%.3g", cc.unbalanced_force_ratio) + "); raise max_steps or servo_max_velocity, or check the porosity");
      }
    }
    advance();
  }
  // Walls stop where they are; the specimen keeps its stress state.
  for (int k : {st_.cell.bottom, st_.cell.top}) {
    sys_->plane_wall(k).servo.enabled = false;
    sys_->plane_wall(k).velocity.setZero();
  }
  start_stage(TriaxialStage::consolidated);
  return true;
}

// The consolidated specimen (checkpointed) gets its lateral boundary for the rest of the test.
bool TriaxialRun::start_boundary() {
  set_specimen_friction(case_.specimen.friction);
  sys_->set_contact(st_.cell.mat_platen, st_.cell.mat_specimen, wall_contact(case_.walls.platen_friction));
  boundary_ = make_lateral_boundary(boundary_context());
  const Installation in = boundary_->install();
  record_.membrane_triangles = in.triangles;
  record_.membrane_ball_radius = in.ball_radius;
  record_.membrane_reference = boundary_->membrane_positions();
  if (!in.settles) {
    begin_shear();
    return true;
  }
  choose_time_step(in.time_step_reason);
  note(in.description);
  start_stage(TriaxialStage::install);
  return true;
}

}  // namespace flexmem::triaxial
