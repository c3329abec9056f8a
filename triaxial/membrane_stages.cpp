// The lateral boundary after consolidation: ball or FEM membrane installation, settling, release,
// clamped bands following the platens, the Eq. 27 follower pressure.
#include "triaxial/run.hpp"

#include <algorithm>
#include <cmath>

#include "dem/membrane_pressure.hpp"
#include "dem/membrane_stiffness.hpp"
#include "core/error.hpp"
#include "meshes/hex_cylinder.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;
using dem::Vec3;

// Membrane material and its contacts exist from the start: the membrane balls join later by
// editing the state (see install_membrane).
void TriaxialRun::add_membrane_material() {
  const MembraneParameters& mp = case_.membrane;
  dem::Material membrane;
  membrane.density = mp.density;
  membrane.local_damping = mp.local_damping;
  st_.mat_membrane = sys_->add_material(membrane);
  sys_->set_contact(st_.mat_membrane, st_.mat_specimen,
                    linear_law(mp.contact_normal_stiffness, mp.contact_shear_stiffness, mp.contact_friction, mp.contact_damping_ratio));
  if (mp.poisson <= 1.0 / 3.0) {
    dem::LinearContactParams self;  // non-bonded membrane balls (wrinkles): as soft as the bonds
    self.normal_stiffness = dem::normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    self.shear_stiffness = dem::shear_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    sys_->set_contact(st_.mat_membrane, st_.mat_membrane, self);
  } else {
    sys_->set_no_contact(st_.mat_membrane, st_.mat_membrane);  // no ball lattice above 1/3 (Eq. 25): never used
  }
  sys_->set_no_contact(st_.mat_membrane, st_.mat_platen);  // §5.1: membrane-platen contacts off
  sys_->set_no_contact(st_.mat_membrane, st_.mat_cylinder);
}

// The membrane replaces the rigid cylinder: the specimen starts at rest, the wall goes.
void TriaxialRun::remove_cylinder_wall() {
  dem::Particles& p = sys_->particles();
  for (int i = 0; i < st_.specimen; ++i) {
    p.velocity[i].setZero();
    p.angular_velocity[i].setZero();
  }
  dem::CylinderWall& cyl = sys_->cylinder_wall(st_.cylinder);
  cyl.servo.enabled = false;
  cyl.radial_velocity = 0.0;
  cyl.enabled = false;
}

// Bands: nodes on or beyond the platen planes (the rings sit on them up to mesh rounding).
void TriaxialRun::find_bands(const std::vector<Vec3>& nodes) {
  st_.band.clear();
  const double tol = 1e-9 * (top_z() - bottom_z());
  for (int k = 0; k < static_cast<int>(nodes.size()); ++k)
    if (nodes[k].z() <= bottom_z() + tol || nodes[k].z() >= top_z() - tol) st_.band.push_back(k);
}

fem::ExplicitMembraneParams TriaxialRun::fem_params(double mass_scaling) const {
  const MembraneParameters& mp = case_.membrane;
  fem::ExplicitMembraneParams params;
  params.material = {mp.young_modulus, mp.poisson, mp.thickness};
  params.density = mp.density;
  params.mass_scaling = mass_scaling;
  params.local_damping = mp.local_damping;  // as for the membrane balls: a like-for-like comparison
  return params;
}

coupling::MembraneContactParams TriaxialRun::fem_contact_params() const {
  const MembraneParameters& mp = case_.membrane;
  coupling::MembraneContactParams c;
  c.law = linear_law(mp.contact_normal_stiffness, mp.contact_shear_stiffness, mp.contact_friction, mp.contact_damping_ratio);
  c.surface_offset = 0.5 * mp.thickness;       // m
  c.skin = 0.25 * case_.specimen.radius_min;  // m: lists rebuilt every few hundred steps at 0.05 m/s
  return c;
}

// FEM membrane on the same hex mesh, its contact surface (t / 2 inside the mid-surface) at the
// wall radius, held fixed while the specimen settles against it.
void TriaxialRun::install_fem_membrane() {
  const MembraneParameters& mp = case_.membrane;
  remove_cylinder_wall();
  const double r_req = membrane_ball_radius(case_);
  meshes::CylinderSpec spec;
  spec.radius = wall_radius() + 0.5 * mp.thickness;
  spec.height = top_z() - bottom_z();
  spec.ball_radius = r_req;
  spec.extension = mp.extension;
  const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  meshes::SurfaceMesh mesh = hex.mesh;
  for (auto& x : mesh.nodes) x.z() += bottom_z();
  st_.membrane_radius = hex.radius;
  st_.membrane_ball_radius = hex.ball_radius;
  st_.membrane_count = static_cast<int>(mesh.nodes.size());
  record_.membrane_ball_radius = hex.ball_radius;
  record_.membrane_triangles = mesh.triangles;

  const double dt_specimen = sys_->critical_time_step();
  st_.specimen_critical_dt = dt_specimen;
  const double contact_k = std::max(mp.contact_normal_stiffness, mp.contact_shear_stiffness);
  const double scale = mp.auto_density ? fem_membrane_mass_scaling(mesh, fem_params(1.0), contact_k, dt_specimen) : 1.0;
  st_.membrane_density_scale = scale;
  fem_ = std::make_unique<TriaxialFemMembrane>(*sys_, mesh, fem_params(scale), fem_contact_params(), case_.specimen.radius_max);
  fem_->hold_all();
  find_bands(mesh.nodes);
  double mass = 0.0;
  for (double m : fem_->membrane().masses()) mass += m;
  const double edge = 2.0 * hex.ball_radius;
  if (case_.specimen.radius_min < edge) {
    note("warning: FEM membrane elements (edge " + fmt("%.4g", edge) + " m) are larger than the smallest particle radius " +
         fmt("%.4g", case_.specimen.radius_min) + " m (ratio " + fmt("%.3g", case_.specimen.radius_min / edge) +
         "): the membrane cannot follow the particles between its nodes; raise membrane.ratio");
  }
  choose_time_step("with FEM membrane; specimen alone " + fmt("%.4g", dt_specimen) + " s, membrane elements " +
                   fmt("%.4g", fem_->membrane().critical_time_step()) + " s");
  note("FEM membrane: " + std::to_string(hex.balls_per_ring) + " nodes per ring x " + std::to_string(hex.rows + 2 * hex.extension_rows) +
       " rows = " + std::to_string(st_.membrane_count) + " nodes, " + std::to_string(mesh.triangles.size()) +
       " SVK triangles (edge " + fmt("%.5g", edge) + " m), mid-surface R = " + fmt("%.5g", hex.radius) + " m (contact surface at " +
       fmt("%.5g", hex.radius - 0.5 * mp.thickness) + " m), mass scale " + fmt("%.4g", scale) + (mp.auto_density ? " (automatic)" : "") +
       ", membrane mass " + fmt("%.4g", mass) + " kg, " + std::to_string(st_.band.size()) + " clamped band nodes");
}

void TriaxialRun::install_membrane() {
  const MembraneParameters& mp = case_.membrane;
  remove_cylinder_wall();

  // Hex membrane at R_wall + gap r, its platen rings on the platens, extending beyond them.
  const double r_req = membrane_ball_radius(case_);  // from the nominal geometry (case file)
  meshes::CylinderSpec spec;
  spec.radius = wall_radius() + mp.gap * r_req;
  spec.height = top_z() - bottom_z();
  spec.ball_radius = r_req;
  spec.extension = mp.extension;
  const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  st_.membrane_radius = hex.radius;
  st_.membrane_ball_radius = hex.ball_radius;
  record_.membrane_ball_radius = hex.ball_radius;
  record_.membrane_triangles = hex.mesh.triangles;
  if (hex.ball_radius >= case_.specimen.radius_min) {
    throw Error(where(case_, "membrane.ratio") + "membrane ball radius " + fmt("%.4g", hex.ball_radius) +
                " m is not smaller than the specimen particles (radius_min " + fmt("%.4g", case_.specimen.radius_min) + " m)");
  }

  // Eq. 25 bond stiffnesses; the membrane's mass is scaled so it does not limit the time step (§3.3.2).
  dem::BondParams bond;
  bond.normal_stiffness = dem::normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
  bond.shear_stiffness = dem::shear_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
  bond.normal_damping_ratio = bond.shear_damping_ratio = mp.damping_ratio;
  const double dt_specimen = sys_->critical_time_step();
  st_.specimen_critical_dt = dt_specimen;
  const double m = 4.0 / 3.0 * M_PI * std::pow(hex.ball_radius, 3) * mp.density;
  // Bound of a membrane ball's diagonal stiffness: six bonds and three specimen contacts.
  const double kt = 6.0 * std::max(bond.normal_stiffness, bond.shear_stiffness) +
                    3.0 * std::max(mp.contact_normal_stiffness, mp.contact_shear_stiffness);
  const double kr = 6.0 * bond.shear_stiffness + 3.0 * mp.contact_shear_stiffness;
  double scale = 1.0;
  if (mp.auto_density) {
    scale = std::max(scale, dt_specimen * dt_specimen * kt / (2.0 * m));
    if (kr > 0.0) scale = std::max(scale, dt_specimen * dt_specimen * kr / (0.8 * m));
  }

  // Added through the state, not add_particle: the engine keeps contact shear history across a
  // list rebuild only when the particle count is unchanged, and the consolidated specimen needs it.
  dem::DemState state = sys_->get_state();
  st_.membrane_first = state.particles.size();
  st_.membrane_count = static_cast<int>(hex.mesh.nodes.size());
  const Vec3 shift(0, 0, bottom_z());
  const double mass = m * scale, inertia = 0.4 * mass * hex.ball_radius * hex.ball_radius;
  for (const auto& x : hex.mesh.nodes) {
    const int id = state.particles.push_back(x + shift, Vec3::Zero(), Vec3::Zero(), hex.ball_radius, mass, inertia, st_.mat_membrane);
    state.particles.fixity[id] = dem::fix_all;  // fixed while the specimen settles (§5.1)
  }
  if (!state.neighbour_reference.empty())
    for (int k = 0; k < st_.membrane_count; ++k) state.neighbour_reference.push_back(state.particles.position[st_.membrane_first + k]);
  state.bond_params.push_back(bond);
  const int params = static_cast<int>(state.bond_params.size()) - 1;
  const auto edges = meshes::unique_edges(hex.mesh);
  for (const auto& e : edges) {
    dem::Bond b;
    b.i = st_.membrane_first + e.nodes[0];
    b.j = st_.membrane_first + e.nodes[1];
    b.params = params;
    b.rest_length = (state.particles.position[b.i] - state.particles.position[b.j]).norm();
    state.bonds.push_back(b);
  }
  state.forces_current = false;  // the membrane contacts are not in the stored forces
  sys_->put_state(state);

  find_bands(membrane_positions());
  if (mp.auto_density) scale *= raise_membrane_mass(dt_specimen);
  st_.membrane_density_scale = scale;
  choose_time_step("with membrane; specimen alone " + fmt("%.4g", dt_specimen) + " s");
  note("membrane: " + std::to_string(hex.balls_per_ring) + " balls per ring x " + std::to_string(hex.rows + 2 * hex.extension_rows) +
       " rows = " + std::to_string(st_.membrane_count) + " balls, r = " + fmt("%.5g", hex.ball_radius) + " m, R = " +
       fmt("%.5g", hex.radius) + " m (R/r = " + fmt("%.2f", hex.ratio) + "), " + std::to_string(edges.size()) +
       " bonds, Kn = " + fmt("%.5g", bond.normal_stiffness) + " N/m, Ks = " + fmt("%.5g", bond.shear_stiffness) +
       " N/m (Eq. 25), mass scale " + fmt("%.4g", scale) + (mp.auto_density ? " (automatic)" : "") + ", " +
       std::to_string(st_.band.size()) + " clamped band balls");
}

// install_membrane's mass bound can be too optimistic (a ball may touch more particles): raise the membrane's mass
// while that raises the engine's estimate; stop when something else (specimen contacts) limits it.
double TriaxialRun::raise_membrane_mass(double dt_specimen) {
  dem::Particles& p = sys_->particles();
  double total = 1.0;
  for (int iteration = 0; iteration < 4; ++iteration) {
    const double before = sys_->critical_time_step();
    if (before >= 0.98 * dt_specimen) break;
    const double factor = std::pow(dt_specimen / before, 2) * 1.05;
    scale_membrane_mass(p, factor);
    const double after = sys_->critical_time_step();
    if (after < 1.01 * before) {  // not the membrane's mass: undo
      scale_membrane_mass(p, 1.0 / factor);
      sys_->critical_time_step();
      break;
    }
    total *= factor;
  }
  const double now = sys_->critical_time_step();
  if (now < 0.98 * dt_specimen) {
    note("the time step is limited by the specimen-membrane contacts (membrane.contact_normal_stiffness = " +
         fmt("%.4g", case_.membrane.contact_normal_stiffness) + " N/m on particles touching several membrane balls), not by the "
         "membrane's mass: critical estimate " + fmt("%.4g", now) + " s vs " + fmt("%.4g", dt_specimen) + " s for the specimen alone");
  }
  return total;
}

void TriaxialRun::scale_membrane_mass(dem::Particles& p, double factor) {
  for (int k = 0; k < st_.membrane_count; ++k) {
    p.mass[st_.membrane_first + k] *= factor;
    p.inertia[st_.membrane_first + k] *= factor;
  }
  sys_->invalidate_neighbours();
}

// install: membrane fixed, specimen settles. release: pressure on, membrane free between the
// platens and clamped beyond them, settle.
bool TriaxialRun::settle() {
  const auto& sp = case_.settle;
  for (;;) {
    if (!poll()) return false;
    const std::int64_t s = sys_->step_count() - st_.stage_start;
    const bool release = st_.stage == TriaxialStage::release;
    if (pressure_active()) update_pressure(s);
    if (release) {
      if (s % update_interval == 0) capture_by_platens();
      follow_platens();
    }
    if (s % case_.consolidation.check_interval == 0) {
      if (release) update_platen_area();
      guard_time_step();
      const HistoryRow row = measure();
      add_row(row);
      check_escape();
      // release: the platens' servo brings sigma_1 to sigma_3 (the cell pressure on the cap).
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
    release_membrane();
    start_stage(TriaxialStage::release);
  } else {
    begin_shear();
  }
  return true;
}

// Clamped bands move with their platen (servo-driven during release).
void TriaxialRun::follow_platens() {
  const double mid = 0.5 * (bottom_z() + top_z());
  const Vec3 vb = sys_->plane_wall(st_.bottom).velocity, vt = sys_->plane_wall(st_.top).velocity;
  for (int k : st_.band) move_band_node(k, membrane_node(k).z() < mid ? vb : vt);
}

// A clamped node: fixed radially, moving with its platen.
void TriaxialRun::move_band_node(int k, const Vec3& velocity) {
  if (fem_) {
    fem_->move_with(k, velocity);
    return;
  }
  dem::Particles& p = sys_->particles();
  const int id = st_.membrane_first + k;
  p.fixity[id] = dem::fix_translation;
  p.prescribed_velocity[id] = velocity;
}

// A free membrane ball that a moving platen has passed lies against the cap's side in the real cell
// (the model has no cap side and no membrane-platen contact): it joins that platen's clamped band.
// Without this, pressure pushed such balls into the cap region and a paper-size T1 blew up at 6 %.
void TriaxialRun::capture_by_platens() {
  const double zb = bottom_z(), zt = top_z();
  std::vector<char> clamped(st_.membrane_count, 0);
  for (int k : st_.band) clamped[k] = 1;
  for (int k = 0; k < st_.membrane_count; ++k) {
    if (clamped[k]) continue;
    const double z = membrane_node(k).z();
    if (z > zb && z < zt) continue;
    move_band_node(k, sys_->plane_wall(z <= zb ? st_.bottom : st_.top).velocity);
    st_.band.push_back(k);
  }
}

// Platen stress over the specimen's mean cross-section V / H (the membrane bulges past R_wall).
void TriaxialRun::update_platen_area() {
  const double area = volumes().divergence / (top_z() - bottom_z());
  sys_->plane_wall(st_.bottom).area = area;
  sys_->plane_wall(st_.top).area = area;
}

void TriaxialRun::release_membrane() {
  if (fem_) {
    fem_->release_all();
  } else {
    dem::Particles& p = sys_->particles();
    for (int k = 0; k < st_.membrane_count; ++k) p.fixity[st_.membrane_first + k] = 0;
  }
  for (int k : st_.band) move_band_node(k, Vec3::Zero());  // clamped: moves with its platen (§3.2)
  for (int k : {st_.bottom, st_.top}) sys_->plane_wall(k).servo = servo();
  update_platen_area();
  update_pressure(0);
}

std::vector<Vec3> TriaxialRun::membrane_positions() const {
  if (fem_) return fem_->positions();
  const auto& x = sys_->particles().position;
  return {x.begin() + st_.membrane_first, x.begin() + st_.membrane_first + st_.membrane_count};
}

Vec3 TriaxialRun::membrane_node(int k) const {
  return fem_ ? fem_->positions()[k] : sys_->particles().position[st_.membrane_first + k];
}

// Eq. 27 follower load, recomputed from the current positions every pressure_interval steps.
void TriaxialRun::update_pressure(std::int64_t stage_step) {
  if (stage_step % case_.membrane.pressure_interval != 0) return;
  auto f = dem::membrane_pressure_forces(record_.membrane_triangles, membrane_positions(), case_.test.confining_stress);
  if (fem_) {
    fem_->set_pressure_forces(std::move(f));
    return;
  }
  auto& ext = sys_->particles().external_force;
  for (int k = 0; k < st_.membrane_count; ++k) ext[st_.membrane_first + k] = f[k];
}

}  // namespace flexmem::triaxial
