// What a history row and a snapshot hold: stresses, volumes (Eqs. 28-29), strains (Eqs. 30-31),
// fabric (Eqs. 32, 42), contacts, membrane profile; and the escape check.
#include "triaxial/run.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "triaxial/fabric.hpp"
#include "triaxial/specimen_volume.hpp"
#include "triaxial/strains.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;
using dem::Vec3;

TriaxialRun::Volumes TriaxialRun::volumes() const {
  Volumes v;
  const double h = top_z() - bottom_z();
  if (membrane_on()) {
    // The specimen side of the membrane: offset by the ball radius or t / 2 (Eqs. 28-29).
    const auto sv = triaxial::specimen_volume(record_.membrane_triangles, membrane_positions(), bottom_z(), top_z(), surface_offset());
    v = {sv.divergence, sv.radial_polyhedron, sv.bottom_area, sv.top_area};
  } else {
    const double a = M_PI * wall_radius() * wall_radius();
    v = {a * h, a * h, a, a};
  }
  return v;
}

TriaxialRun::ContactSets TriaxialRun::contact_sets() const {
  ContactSets out;
  const auto& x = sys_->particles().position;
  for (const dem::ContactView& c : sys_->contacts()) {
    if (c.i < st_.specimen && c.j < st_.specimen) {
      out.normals.push_back(c.normal);
      out.normal_forces.push_back(c.normal_force);
      out.pairs.push_back({c.i, c.j});
    } else if (c.i < st_.specimen && ball_on() && c.j >= st_.membrane_first) {
      const Vec3 on_membrane = -(c.normal_force * c.normal + c.shear_force);
      Vec3 er(x[c.j].x(), x[c.j].y(), 0.0);
      if (er.norm() > 0.0) out.membrane_radial_force += on_membrane.dot(er.normalized());
    }
  }
  if (fem_) out.membrane_radial_force = fem_->outward_contact_force();
  return out;
}

HistoryRow TriaxialRun::measure() const {
  HistoryRow r;
  r.stage = st_.stage;
  r.step = static_cast<double>(sys_->step_count());
  r.time = sys_->time();
  const double h = top_z() - bottom_z();
  r.height = h;
  const Volumes vol = volumes();
  r.volume_divergence = vol.divergence;
  r.volume_radial = vol.radial;
  r.cross_section = membrane_on() ? vol.divergence / h : M_PI * wall_radius() * wall_radius();
  const auto& P = sys_->particles();
  double solid = 0.0, radius_sum = 0.0;
  for (int i = 0; i < st_.specimen; ++i) {
    solid += 4.0 / 3.0 * M_PI * std::pow(P.radius[i], 3);
    radius_sum += P.radius[i];
  }
  r.porosity = 1.0 - solid / vol.divergence;
  const dem::WallLoad top = sys_->plane_wall_load(st_.top), bottom = sys_->plane_wall_load(st_.bottom);
  r.top_force = top.normal_force;
  r.bottom_force = bottom.normal_force;
  r.wall_stress_top = top.stress;
  r.wall_stress_bottom = bottom.stress;
  r.wall_stress_lateral = sys_->cylinder_wall(st_.cylinder).enabled ? sys_->cylinder_wall_load(st_.cylinder).stress : nan;
  // sigma_1 from the mean platen force over the mean cross-section V / H (the lab's area correction).
  r.sigma1 = 0.5 * (top.normal_force + bottom.normal_force) / r.cross_section;
  r.sigma3_applied = case_.test.confining_stress;
  const ContactSets cs = contact_sets();
  if (membrane_on()) {
    const double lateral = 2.0 * std::sqrt(M_PI * r.cross_section) * h;  // 2 pi R_mean H
    r.sigma3_measured = cs.membrane_radial_force / lateral;
  } else {
    r.sigma3_measured = r.wall_stress_lateral;
  }
  r.q = triaxial::deviator_stress(r.sigma1, r.sigma3_applied);
  r.p = triaxial::mean_stress(r.sigma1, r.sigma3_applied);
  const triaxial::CoordinationNumber z = triaxial::coordination_number(cs.pairs, st_.specimen);
  r.coordination = z.mean;
  r.coordination_mechanical = z.mechanical;
  if (!cs.normals.empty()) {
    const Eigen::Matrix3d phi = triaxial::fabric_tensor(cs.normals);
    const triaxial::PrincipalFabric pf = triaxial::principal_fabric(phi);
    r.fabric_1 = pf.values[0];
    r.fabric_2 = pf.values[1];
    r.fabric_3 = pf.values[2];
    r.fabric_zz = phi(2, 2);
    r.anisotropy = triaxial::anisotropy_degree(phi);
  } else {
    r.fabric_1 = r.fabric_2 = r.fabric_3 = r.fabric_zz = r.anisotropy = nan;
  }
  // Unbalanced force ratio: mean |F| of free specimen particles over the mean contact force.
  double unbalanced = 0.0, contact = 0.0;
  for (int i = 0; i < st_.specimen; ++i) unbalanced += P.force[i].norm();
  for (double f : cs.normal_forces) contact += std::abs(f);
  unbalanced /= std::max(1, st_.specimen);
  r.unbalanced_ratio = cs.normal_forces.empty() || contact == 0.0 ? (unbalanced > 0 ? 1.0 : 0.0)
                                                                 : unbalanced / (contact / cs.normal_forces.size());
  r.kinetic_energy = sys_->kinetic_energy() + (fem_ ? fem_->kinetic_energy() : 0.0);
  if (st_.stage == TriaxialStage::shear || st_.stage == TriaxialStage::done) {
    r.axial_strain = triaxial::axial_strain(st_.H0, h);
    r.volumetric_strain = triaxial::volumetric_strain(st_.V0, vol.divergence);
    r.volumetric_strain_radial = triaxial::volumetric_strain(st_.V0_radial, vol.radial);
    // Inertial number I = gamma_dot d sqrt(rho / p) with gamma_dot = 2 v / H.
    const double d = 2.0 * radius_sum / std::max(1, st_.specimen);
    r.inertial_number = 2.0 * case_.test.platen_speed / h * d * std::sqrt(case_.specimen.density / std::max(r.p, 1e-30));
  } else {
    r.axial_strain = r.volumetric_strain = r.volumetric_strain_radial = r.inertial_number = nan;
  }
  r.barrelling = membrane_on() ? triaxial::barrelling(profile()) : 0.0;
  return r;
}

triaxial::MembraneProfile TriaxialRun::profile() const {
  return triaxial::membrane_profile(membrane_positions(), bottom_z(), top_z(), static_cast<int>(case_.output.profile_bins));
}

Snapshot TriaxialRun::take_snapshot(double strain) const {
  Snapshot s;
  s.axial_strain = strain;
  s.time = sys_->time();
  s.step = sys_->step_count();
  const auto& P = sys_->particles();
  s.particle_position.assign(P.position.begin(), P.position.begin() + st_.specimen);
  s.particle_velocity.assign(P.velocity.begin(), P.velocity.begin() + st_.specimen);
  s.particle_radius.assign(P.radius.begin(), P.radius.begin() + st_.specimen);
  const ContactSets cs = contact_sets();
  s.contact_pairs = cs.pairs;
  s.contact_normal_force = cs.normal_forces;
  if (membrane_on()) {
    s.membrane_position = membrane_positions();
    const triaxial::MembraneProfile pr = profile();
    s.profile_z = pr.z;
    s.profile_radius = pr.radius;
  }
  bool any = false;
  for (double f : cs.normal_forces) any = any || f > 0.0;
  if (any) {
    const triaxial::ForcePdf pdf = triaxial::normal_force_pdf(cs.normal_forces, static_cast<int>(case_.output.pdf_bins), case_.output.pdf_max_ratio);
    s.pdf_edges = pdf.bin_edges;
    s.pdf_density = pdf.density;
  }
  return s;
}

// A specimen particle outside the membrane (or platens) means the boundary failed: stop.
void TriaxialRun::check_escape() {
  const auto& x = sys_->particles().position;
  const double r_max = case_.specimen.radius_max;
  double limit = membrane_on() ? st_.membrane_radius + 2.0 * st_.membrane_ball_radius + r_max : wall_radius() + r_max;
  if (fem_) {
    fem_->check_elements(sys_->step_count());
    const int folded = fem_->membrane().folded_elements();
    if (folded > 2 * reported_folds_) {  // wrinkles where the membrane meets the platens: worth knowing, not an error
      note("FEM membrane: " + std::to_string(folded) + " of " + std::to_string(record_.membrane_triangles.size()) +
           " elements folded over (normal turned > 90 degrees) at step " + std::to_string(sys_->step_count()));
      reported_folds_ = folded;
    }
    double widest = 0.0;  // a sphere inside the FEM surface has its centre within the bulge
    for (const Vec3& n : fem_->positions()) widest = std::max(widest, std::hypot(n.x(), n.y()));
    limit = widest + r_max;
  }
  for (int i = 0; i < st_.specimen; ++i) {
    const double rho = std::hypot(x[i].x(), x[i].y());
    if (rho > limit || x[i].z() < bottom_z() - r_max || x[i].z() > top_z() + r_max || !x[i].allFinite()) {
      throw Error("particle " + std::to_string(i) + " escaped the specimen at (" + fmt("%.5g", x[i].x()) + ", " +
                  fmt("%.5g", x[i].y()) + ", " + fmt("%.5g", x[i].z()) + ") m, radial distance " + fmt("%.5g", rho) +
                  " m > " + fmt("%.5g", limit) + " m: the membrane let it through (time step, membrane stiffness or ball size)");
    }
  }
}

}  // namespace flexmem::triaxial
