#include "triaxial/boundaries/membrane_boundary.hpp"

#include <cmath>

#include "dem/membrane_pressure.hpp"
#include "triaxial/run_detail.hpp"
#include "triaxial/specimen_volume.hpp"

namespace flexmem::triaxial {

using dem::Vec3;

void MembraneBoundary::enter_stage(TriaxialStage s) {
  if (s == TriaxialStage::release) release();
  // Shear: the bands take the platens' speed. No second mass raise here: a paper-size T1 whose
  // membrane mass was raised x2.8 at this point blew up twice while shearing (4-6 % strain).
  if (s == TriaxialStage::shear) follow_platens();
}

void MembraneBoundary::before_step(TriaxialStage s, std::int64_t stage_step) {
  if (s == TriaxialStage::release) {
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
  return voronoi_volume(centres, radii, bottom(), top(), ContactSurface{triangles_, nodes, surface_offset()}, core);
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

// Platen stress over the specimen's mean cross-section V / H (the membrane bulges past R_wall).
void MembraneBoundary::update_platen_area() {
  dem::DemSystem& d = ctx_.dem;
  const double area = volumes().divergence / (top() - bottom());
  d.plane_wall(ctx_.cell.bottom).area = area;
  d.plane_wall(ctx_.cell.top).area = area;
}

// Eq. 27 follower load, recomputed from the current positions every pressure_interval steps.
void MembraneBoundary::update_pressure(std::int64_t stage_step) {
  if (stage_step % ctx_.c.membrane.pressure_interval != 0) return;
  apply_pressure(dem::membrane_pressure_forces(triangles_, membrane_positions(), ctx_.c.test.confining_stress));
}

}  // namespace flexmem::triaxial
