#include "triaxial/boundaries/membrane_boundary.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "dem/membrane_pressure.hpp"
#include "triaxial/run_detail.hpp"
#include "triaxial/specimen_volume.hpp"

namespace flexmem::triaxial {

using dem::Vec3;

void MembraneBoundary::enter_stage(TriaxialStage s) {
  if (s == TriaxialStage::release) {
    if (handover()) {  // the cylinder carries nothing now
      dem::CylinderWall& cyl = ctx_.dem.cylinder_wall(ctx_.cell.cylinder);
      cyl.servo.enabled = false;
      cyl.radial_velocity = 0.0;
      cyl.enabled = false;
    }
    release();
  }
  // Shear: the bands take the platens' speed. No second mass raise here: a paper-size T1 whose
  // membrane mass was raised x2.8 at this point blew up twice while shearing (4-6 % strain).
  if (s == TriaxialStage::shear) follow_platens();
}

void MembraneBoundary::before_step(TriaxialStage s, std::int64_t stage_step) {
  if (s == TriaxialStage::install && handover()) {
    if (stage_step % triaxial_detail::update_interval == 0) capture_by_platens();  // as in release: no ball into the cap region
    update_pressure(stage_step);
    if (stage_step % ctx_.c.consolidation.check_interval == 0) hand_over_load();
  } else if (s == TriaxialStage::release) {
    update_pressure(stage_step);
    if (stage_step % triaxial_detail::update_interval == 0) capture_by_platens();
    follow_platens();  // servo-driven platens
  } else if (s == TriaxialStage::shear) {
    if (stage_step % triaxial_detail::update_interval == 0) capture_by_platens();
    update_pressure(stage_step);
  }
}

void MembraneBoundary::before_row(TriaxialStage s) {
  if (s == TriaxialStage::release) update_platen_area();
}

// The specimen side of the membrane: offset by the ball radius or t / 2 (Eqs. 28-29).
BoundaryVolumes MembraneBoundary::volumes() const {
  const double zb = bottom(), zt = top();
  const SpecimenVolume sv = specimen_volume(triangles_, membrane_positions(), zb, zt, surface_offset());
  return {sv.divergence, sv.radial_polyhedron, sv.divergence / (zt - zb)};
}

// Closed by the same contact surface as Eq. 28, so the total equals the divergence volume.
VoronoiVolume MembraneBoundary::voronoi_cells(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                                              const CoreRegion& core) const {
  const std::vector<Eigen::Vector3d> nodes = membrane_positions();
  return voronoi_volume(centres, radii, bottom(), top(), ContactSurface{triangles_, nodes, surface_offset()}, core, false,
                        ctx_.dem.threads());
}

double MembraneBoundary::sigma3_measured(const BoundaryVolumes& v, double height) const {
  const double lateral = 2.0 * std::sqrt(M_PI * v.cross_section) * height;  // 2 pi R_mean H
  return outward_contact_force() / lateral;
}

BoundaryState MembraneBoundary::save() const {
  BoundaryState s;
  BoundaryState::Table triangles{3, {}};
  for (const auto& t : triangles_) triangles.values.insert(triangles.values.end(), {double(t[0]), double(t[1]), double(t[2])});
  s.put("triangles", std::move(triangles));
  s.put("band", band_);
  save_own(s);
  return s;
}

void MembraneBoundary::restore(const BoundaryState& s) {
  const std::vector<double>& t = s.table("triangles", 3).values;
  triangles_.resize(t.size() / 3);
  for (std::size_t k = 0; k < triangles_.size(); ++k)
    for (int c = 0; c < 3; ++c) triangles_[k][c] = static_cast<int>(t[3 * k + c]);
  band_ = s.integers("band");
  restore_own(s);
}

void MembraneBoundary::remove_cylinder_wall() {
  dem::DemSystem& d = ctx_.dem;
  dem::Particles& p = d.particles();
  for (int i = 0; i < ctx_.cell.specimen; ++i) {
    p.velocity[i].setZero();
    p.angular_velocity[i].setZero();
  }
  dem::CylinderWall& cyl = d.cylinder_wall(ctx_.cell.cylinder);
  cyl.servo.enabled = false;
  cyl.radial_velocity = 0.0;
  cyl.enabled = false;
}

double MembraneBoundary::outermost_particle() const {
  const dem::Particles& p = ctx_.dem.particles();
  double outer = 0.0;
  for (int i = 0; i < ctx_.cell.specimen; ++i) outer = std::max(outer, std::hypot(p.position[i].x(), p.position[i].y()) + p.radius[i]);
  return outer;
}

// The membrane goes free under pressure on the specimen the cylinder still holds at sigma_3.
void MembraneBoundary::begin_handover() { release(); }

// The cylinder's servo aims at what the membrane does not yet carry, so the specimen keeps sigma_3
// while the membrane settles onto it and the cylinder backs off: no pre-load, no loss of contact.
void MembraneBoundary::hand_over_load() {
  const double target = ctx_.c.test.confining_stress;
  const double carried = sigma3_measured(volumes(), top() - bottom());
  dem::CylinderWall& cyl = ctx_.dem.cylinder_wall(ctx_.cell.cylinder);
  cyl.servo.target_stress = std::max(0.0, target - carried);
}

bool MembraneBoundary::installed(const HistoryRow& row) const {
  if (!handover()) return true;
  const double target = ctx_.c.test.confining_stress, tol = ctx_.c.settle.sigma3_tolerance;
  return row.wall_stress_lateral <= tol * target && std::abs(row.sigma3_measured - target) <= tol * target;
}

void MembraneBoundary::find_bands(const std::vector<Vec3>& nodes) {
  band_.clear();
  const double zb = bottom(), zt = top();
  const double tol = 1e-9 * (zt - zb);
  for (int k = 0; k < static_cast<int>(nodes.size()); ++k)
    if (nodes[k].z() <= zb + tol || nodes[k].z() >= zt - tol) band_.push_back(k);
}

// Pressure on, the membrane free between the platens and clamped beyond them (§3.2).
void MembraneBoundary::release() {
  free_all_nodes();
  for (int k : band_) clamp(k, Vec3::Zero());
  update_platen_area();
  update_pressure(0);
}

// Clamped bands move with their platen.
void MembraneBoundary::follow_platens() {
  dem::DemSystem& d = ctx_.dem;
  const double mid = 0.5 * (bottom() + top());
  const Vec3 vb = d.plane_wall(ctx_.cell.bottom).velocity, vt = d.plane_wall(ctx_.cell.top).velocity;
  for (int k : band_) clamp(k, node(k).z() < mid ? vb : vt);
}

// A free node that a moving platen has passed lies against the cap's side in the real cell (the
// model has no cap side and no membrane-platen contact): it joins that platen's clamped band.
// Without this, pressure pushed such balls into the cap region and a paper-size T1 blew up at 6 %.
void MembraneBoundary::capture_by_platens() {
  dem::DemSystem& d = ctx_.dem;
  const double zb = bottom(), zt = top();
  const int n = node_count();
  std::vector<char> clamped(n, 0);
  for (int k : band_) clamped[k] = 1;
  for (int k = 0; k < n; ++k) {
    if (clamped[k]) continue;
    const double z = node(k).z();
    if (z > zb && z < zt) continue;
    clamp(k, d.plane_wall(z <= zb ? ctx_.cell.bottom : ctx_.cell.top).velocity);
    band_.push_back(k);
  }
}

double MembraneBoundary::section_area() const {
  if (!(ctx_.cell.consolidated_area > 0.0)) throw Error("membrane boundary installed before the specimen's consolidated cross-section was recorded");
  return ctx_.cell.consolidated_area;
}

// The platen servo reads sigma_1 on the basis of the history (the consolidated cell's cross-section
// before shearing), not V / H, which the membrane sunk into the surface voids makes smaller, nor the
// cylinder's radius after it backed off in the handover (1.5-2.6 % more area at default size).
void MembraneBoundary::update_platen_area() {
  dem::DemSystem& d = ctx_.dem;
  d.plane_wall(ctx_.cell.bottom).area = section_area();
  d.plane_wall(ctx_.cell.top).area = section_area();
}

// Eq. 27 follower load, recomputed from the current positions every pressure_interval steps, on the
// contact surface (nodes moved surface_offset() to the specimen side): its force balances the contact
// forces on the specimen's lateral surface, so the effective sigma_3 is the applied one. On the node
// surface (ball centres) it would be (1 + offset / R) too high.
void MembraneBoundary::update_pressure(std::int64_t stage_step) {
  if (stage_step % ctx_.c.membrane.pressure_interval != 0) return;
  apply_pressure(dem::membrane_pressure_forces(triangles_, pressure_surface(), ctx_.c.test.confining_stress));
}

std::vector<Vec3> MembraneBoundary::pressure_surface() const {
  const std::vector<Vec3> nodes = membrane_positions();
  if (ctx_.c.membrane.pressure_surface == "nodes") return nodes;
  return offset_surface(triangles_, nodes, surface_offset());
}

// Free nodes only: the clamped bands are held by their platens.
double MembraneBoundary::unbalanced_ratio() const {
  const int n = node_count();
  if (n == 0) return 0.0;
  std::vector<char> clamped(n, 0);
  for (int k : band_) clamped[k] = 1;
  const std::vector<Vec3> pressure = dem::membrane_pressure_forces(triangles_, pressure_surface(), ctx_.c.test.confining_stress);
  double net = 0.0, load = 0.0;
  int free = 0;
  for (int k = 0; k < n; ++k) {
    if (clamped[k]) continue;
    net += node_force(k).norm();
    load += pressure[k].norm();
    ++free;
  }
  if (free == 0 || load == 0.0) return 0.0;
  return net / load;
}

}  // namespace flexmem::triaxial
