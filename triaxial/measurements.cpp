// What a history row and a snapshot hold: stresses, volumes (Eqs. 28-29), strains (Eqs. 30-31),
// fabric (Eqs. 32, 42), contacts, membrane profile; and the escape check. The boundary supplies its
// volumes, sigma_3 and membrane nodes.
#include "triaxial/run.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "triaxial/fabric.hpp"
#include "triaxial/membrane_axial_force.hpp"
#include "triaxial/specimen_volume.hpp"
#include "triaxial/strains.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;
using dem::Vec3;

TriaxialRun::ContactSets TriaxialRun::contact_sets(const std::vector<dem::ContactView>& contacts) const {
  ContactSets out;
  const int n = st_.cell.specimen;
  for (const dem::ContactView& c : contacts) {
    if (c.i >= n || c.j >= n) continue;
    out.normals.push_back(c.normal);
    out.normal_forces.push_back(c.normal_force);
    out.pairs.push_back({c.i, c.j});
  }
  return out;
}

VoronoiVolume TriaxialRun::voronoi_cells() {
  const auto& P = sys_->particles();
  const int n = st_.cell.specimen;
  const std::vector<Vec3> centres(P.position.begin(), P.position.begin() + n);
  const std::vector<double> radii(P.radius.begin(), P.radius.begin() + n);
  const double radius = 0.5 * case_.specimen.diameter, d_max = 2.0 * case_.specimen.radius_max;
  try {
    // A specimen narrower than 4 d_max (the --quick ones) has no core region: porosity NaN.
    const CoreRegion core = radius > 2.0 * d_max ? default_core_region(radius, bottom_z(), top_z(), d_max) : CoreRegion{};
    return boundary_->voronoi_cells(centres, radii, core);
  } catch (const Error& e) {
    if (!voronoi_noted_) note("warning: no Voronoi volume from step " + std::to_string(sys_->step_count()) + " on: " + e.what());
    voronoi_noted_ = true;
    VoronoiVolume none;
    none.total = none.core_porosity = nan;
    return none;
  }
}

// The lab's area correction, the same for every boundary: A = A0 (1 - e_v) / (1 - e_a) = A0 (V / V0) (H0 / H)
// while shearing (engineering strains from the start of shearing, V the boundary's Eq. 28 volume, A0 the
// cross-section of the cell the specimen was consolidated in, shared by every boundary of that specimen);
// before shearing the boundary's section_area() (the rigid cylinder's pi R^2 where it is now; a membrane's
// A0). For a membrane the volume it sinks into the surface voids before shearing drops out.
double TriaxialRun::lab_area(double volume, double height) const {
  const bool sheared = st_.stage == TriaxialStage::shear || st_.stage == TriaxialStage::done;
  if (sheared) return st_.cell.consolidated_area * (volume / st_.V0) * (st_.H0 / height);  // A0: one for every boundary
  return boundary_->section_area();
}

double TriaxialRun::cell_area() const {
  const double r = triaxial::wall_radius(*sys_, st_.cell);
  return M_PI * r * r;
}

HistoryRow TriaxialRun::measure() {
  HistoryRow r;
  r.stage = st_.stage;
  r.step = static_cast<double>(sys_->step_count());
  r.time = sys_->time();
  const double h = top_z() - bottom_z();
  r.height = h;
  const BoundaryVolumes vol = boundary_->volumes();
  r.volume_divergence = vol.divergence;
  r.volume_radial = vol.radial;
  r.cross_section = vol.cross_section;
  const auto& P = sys_->particles();
  const int n = st_.cell.specimen;
  double solid = 0.0, radius_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    solid += 4.0 / 3.0 * M_PI * std::pow(P.radius[i], 3);
    radius_sum += P.radius[i];
  }
  r.porosity = 1.0 - solid / vol.divergence;
  const VoronoiVolume cells = voronoi_cells();
  r.volume_voronoi = cells.total;
  r.core_porosity_voronoi = cells.core_porosity;
  const dem::WallLoad top = sys_->plane_wall_load(st_.cell.top), bottom = sys_->plane_wall_load(st_.cell.bottom);
  r.top_force = top.normal_force;
  r.bottom_force = bottom.normal_force;
  r.wall_stress_top = top.stress;
  r.wall_stress_bottom = bottom.stress;
  const int cyl = st_.cell.cylinder;
  r.wall_stress_lateral = sys_->cylinder_wall(cyl).enabled ? sys_->cylinder_wall_load(cyl).stress : nan;
  // sigma_1 on one basis for every boundary: the mean platen force over the lab's area (lab_area()).
  // The mean section V / H beside it differs between boundaries by the membrane sunk into the surface voids.
  const double axial = 0.5 * (top.normal_force + bottom.normal_force);
  r.area_lab = lab_area(vol.divergence, h);
  r.sigma1 = axial / r.area_lab;
  r.sigma1_mean_section = axial / r.cross_section;
  r.sigma3_applied = case_.test.confining_stress;
  const ContactSets cs = contact_sets(sys_->contacts());
  r.sigma3_measured = boundary_->sigma3_measured(vol, h);
  r.q = triaxial::deviator_stress(r.sigma1, r.sigma3_applied);
  r.q_measured = triaxial::deviator_stress(r.sigma1, r.sigma3_measured);
  r.p = triaxial::mean_stress(r.sigma1, r.sigma3_applied);
  r.membrane_unbalanced_ratio = boundary_->unbalanced_ratio();
  const MembraneAxialForce side = boundary_->axial_contact_force(0.5 * (top_z() + bottom_z()));
  r.membrane_axial_force_upper = side.upper;
  r.membrane_axial_force_lower = side.lower;
  r.q_mid_height = mid_height_deviator(r);
  const triaxial::CoordinationNumber z = triaxial::coordination_number(cs.pairs, n);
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
  for (int i = 0; i < n; ++i) unbalanced += P.force[i].norm();
  for (double f : cs.normal_forces) contact += std::abs(f);
  unbalanced /= std::max(1, n);
  r.unbalanced_ratio = cs.normal_forces.empty() || contact == 0.0 ? (unbalanced > 0 ? 1.0 : 0.0)
                                                                 : unbalanced / (contact / cs.normal_forces.size());
  r.kinetic_energy = sys_->kinetic_energy() + boundary_->kinetic_energy();
  if (st_.stage == TriaxialStage::shear || st_.stage == TriaxialStage::done) {
    r.axial_strain = triaxial::axial_strain(st_.H0, h);
    r.volumetric_strain = triaxial::volumetric_strain(st_.V0, vol.divergence);
    r.volumetric_strain_radial = triaxial::volumetric_strain(st_.V0_radial, vol.radial);
    const bool cells_ok = std::isfinite(st_.V0_voronoi) && std::isfinite(cells.total);
    r.volumetric_strain_voronoi = cells_ok ? triaxial::volumetric_strain(st_.V0_voronoi, cells.total) : nan;
    // Inertial number I = gamma_dot d sqrt(rho / p) with gamma_dot = 2 v / H.
    const double d = 2.0 * radius_sum / std::max(1, n);
    r.inertial_number = 2.0 * case_.test.platen_speed / h * d * std::sqrt(case_.specimen.density / std::max(r.p, 1e-30));
  } else {
    r.axial_strain = r.volumetric_strain = r.volumetric_strain_radial = r.volumetric_strain_voronoi = r.inertial_number = nan;
  }
  const std::vector<Vec3> membrane = boundary_->membrane_positions();
  r.barrelling = membrane.empty() ? 0.0 : triaxial::barrelling(profile(membrane));
  return r;
}

triaxial::MembraneProfile TriaxialRun::profile(const std::vector<Vec3>& membrane) const {
  return triaxial::membrane_profile(membrane, bottom_z(), top_z(), static_cast<int>(case_.output.profile_bins));
}

Snapshot TriaxialRun::take_snapshot(double strain) const {
  Snapshot s;
  s.axial_strain = strain;
  s.time = sys_->time();
  s.step = sys_->step_count();
  const auto& P = sys_->particles();
  const int n = st_.cell.specimen;
  s.particle_position.assign(P.position.begin(), P.position.begin() + n);
  s.particle_velocity.assign(P.velocity.begin(), P.velocity.begin() + n);
  s.particle_radius.assign(P.radius.begin(), P.radius.begin() + n);
  const std::vector<dem::ContactView> contacts = sys_->contacts();
  const ContactSets cs = contact_sets(contacts);
  s.contact_pairs = cs.pairs;
  s.contact_normal_force = cs.normal_forces;
  s.particles = particle_fields(contacts, P.position, P.radius, n, record_.shear_start_particles);
  s.membrane_position = boundary_->membrane_positions();
  // Older checkpoints lack the installed membrane: no membrane fields then.
  if (!s.membrane_position.empty() && record_.membrane_reference.size() == s.membrane_position.size()) {
    const MembraneParameters& mp = case_.membrane;
    s.membrane = membrane_fields(record_.membrane_triangles, record_.membrane_reference, record_.shear_start_membrane,
                                 s.membrane_position, boundary_->membrane_contact_forces(),
                                 {mp.young_modulus, mp.poisson, mp.thickness}, fem::membrane_law(mp.fem_law));
  }
  if (!s.membrane_position.empty()) {
    const triaxial::MembraneProfile pr = profile(s.membrane_position);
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

// A specimen particle outside the boundary (or platens) means the boundary failed: stop.
void TriaxialRun::check_escape() {
  boundary_->check(sys_->step_count());
  const auto& x = sys_->particles().position;
  const double r_max = case_.specimen.radius_max;
  const double limit = boundary_->containment_radius() + r_max;
  for (int i = 0; i < st_.cell.specimen; ++i) {
    const double rho = std::hypot(x[i].x(), x[i].y());
    if (rho > limit || x[i].z() < bottom_z() - r_max || x[i].z() > top_z() + r_max || !x[i].allFinite()) {
      throw Error("particle " + std::to_string(i) + " escaped the specimen at (" + fmt("%.5g", x[i].x()) + ", " +
                  fmt("%.5g", x[i].y()) + ", " + fmt("%.5g", x[i].z()) + ") m, radial distance " + fmt("%.5g", rho) +
                  " m > " + fmt("%.5g", limit) + " m: the membrane let it through (time step, membrane stiffness or ball size)");
    }
  }
}

}  // namespace flexmem::triaxial
