#include "triaxial/boundaries/ball_membrane.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "dem/area_term.hpp"
#include "dem/membrane_stiffness.hpp"
#include "meshes/hex_cylinder.hpp"
#include "triaxial/run_detail.hpp"

namespace flexmem::triaxial {

using dem::Vec3;
using triaxial_detail::fmt;

Installation BallMembrane::install() {
  const TriaxialCase& c = ctx_.c;
  const MembraneParameters& mp = c.membrane;
  dem::DemSystem& d = ctx_.dem;
  const bool touching = handover();
  if (!touching) remove_cylinder_wall();
  const dem::LinearContactParams self_contact = set_membrane_self_contact(d, c, ctx_.cell.mat_membrane);

  // Hex membrane, its platen rings on the platens, extending beyond them: handover, the balls rest on
  // the outermost particle (a ball at R clears a particle at rho with radius a when R >= rho + a + r;
  // the mesh fixes r from R, so R is iterated); gap, at R_wall + gap r (§5.1), which presses the
  // surface particles by (1 - gap) r.
  const double r_req = membrane_ball_radius(c);  // from the nominal geometry (case file)
  const double outer = outermost_particle();
  meshes::CylinderSpec spec;
  spec.radius = touching ? outer + r_req : wall_radius(d, ctx_.cell) + mp.gap * r_req;
  spec.height = top() - bottom();
  spec.ball_radius = r_req;
  spec.extension = mp.extension;
  meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  for (int k = 0; touching && k < 8 && hex.radius < outer + hex.ball_radius; ++k) {
    spec.radius = outer + hex.ball_radius * (1.0 + 1e-9);
    hex = meshes::make_hex_cylinder(spec);
  }
  membrane_radius_ = hex.radius;
  ball_radius_ = hex.ball_radius;
  triangles_ = hex.mesh.triangles;
  if (hex.ball_radius >= c.specimen.radius_min) {
    throw Error(where(c, "membrane.ratio") + "membrane ball radius " + fmt("%.4g", hex.ball_radius) +
                " m is not smaller than the specimen particles (radius_min " + fmt("%.4g", c.specimen.radius_min) + " m)");
  }

  // Eq. 25 bond stiffnesses, or with the area term (docs/area_term.md) each edge's triangle shares
  // (Ks = 0) and one area term per triangle; the membrane's mass is scaled so it does not limit
  // the time step (§3.3.2).
  const bool area = uses_area_term(c);
  dem::BondParams bond;
  std::vector<int> edge_params;  // per unique edge: index into the bond params added below
  std::vector<dem::BondParams> params;
  const auto edges = meshes::unique_edges(hex.mesh);
  double area_node_stiffness = 0.0;
  if (area) {
    area_terms_ = dem::make_area_terms(hex.mesh.triangles, hex.mesh.nodes, mp.young_modulus, mp.poisson, mp.thickness);
    const std::vector<dem::EdgeSpring> springs = dem::edge_springs(area_terms_);  // sorted like unique_edges
    for (const dem::EdgeSpring& e : springs) {
      // Equal shares (interior, boundary) share one params entry; round-off apart counts as equal.
      int found = -1;
      for (std::size_t k = 0; k < params.size(); ++k)
        if (std::abs(params[k].normal_stiffness - e.stiffness) <= 1e-9 * e.stiffness) found = static_cast<int>(k);
      if (found < 0) {
        dem::BondParams b;
        b.normal_stiffness = e.stiffness;
        b.normal_damping_ratio = b.shear_damping_ratio = mp.damping_ratio;
        params.push_back(b);
        found = static_cast<int>(params.size()) - 1;
      }
      edge_params.push_back(found);
    }
    for (double k : dem::area_term_node_stiffness(area_terms_, static_cast<int>(hex.mesh.nodes.size())))
      area_node_stiffness = std::max(area_node_stiffness, k);
    bond = params.front();
    for (const dem::BondParams& b : params) bond.normal_stiffness = std::max(bond.normal_stiffness, b.normal_stiffness);
  } else {
    bond.normal_stiffness = dem::normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    bond.shear_stiffness = dem::shear_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    bond.normal_damping_ratio = bond.shear_damping_ratio = mp.damping_ratio;
    params.push_back(bond);
    edge_params.assign(edges.size(), 0);
  }
  const double dt_specimen = d.critical_time_step();
  const double m = 4.0 / 3.0 * M_PI * std::pow(hex.ball_radius, 3) * mp.density;
  // Bound of a membrane ball's diagonal stiffness: six bonds, its area terms and three specimen contacts.
  const double kt = 6.0 * std::max(bond.normal_stiffness, bond.shear_stiffness) + area_node_stiffness +
                    3.0 * std::max(mp.contact_normal_stiffness, mp.contact_shear_stiffness);
  const double kr = 6.0 * bond.shear_stiffness + 3.0 * mp.contact_shear_stiffness;
  double scale = 1.0;
  if (mp.auto_density) {
    scale = std::max(scale, dt_specimen * dt_specimen * kt / (2.0 * m));
    if (kr > 0.0) scale = std::max(scale, dt_specimen * dt_specimen * kr / (0.8 * m));
  }

  // Added through the state, not add_particle: the engine keeps contact shear history across a
  // list rebuild only when the particle count is unchanged, and the consolidated specimen needs it.
  dem::DemState state = d.get_state();
  first_ = state.particles.size();
  count_ = static_cast<int>(hex.mesh.nodes.size());
  const Vec3 shift(0, 0, bottom());
  const double mass = m * scale, inertia = 0.4 * mass * hex.ball_radius * hex.ball_radius;
  for (const auto& x : hex.mesh.nodes) {
    const int id = state.particles.push_back(x + shift, Vec3::Zero(), Vec3::Zero(), hex.ball_radius, mass, inertia, ctx_.cell.mat_membrane);
    state.particles.fixity[id] = dem::fix_all;  // fixed while the specimen settles (§5.1), or until the handover starts
  }
  if (!state.neighbour_reference.empty())
    for (int k = 0; k < count_; ++k) state.neighbour_reference.push_back(state.particles.position[first_ + k]);
  const int first_params = static_cast<int>(state.bond_params.size());
  for (const dem::BondParams& b : params) state.bond_params.push_back(b);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const meshes::Edge& e = edges[k];
    dem::Bond b;
    b.i = first_ + e.nodes[0];
    b.j = first_ + e.nodes[1];
    b.params = first_params + edge_params[k];
    b.rest_length = (state.particles.position[b.i] - state.particles.position[b.j]).norm();
    state.bonds.push_back(b);
  }
  state.forces_current = false;  // the membrane contacts are not in the stored forces
  d.put_state(state);
  register_area_terms();

  find_bands(membrane_positions());
  if (mp.auto_density) scale *= raise_membrane_mass(dt_specimen);
  if (touching) begin_handover();
  Installation in;
  in.settles = true;
  in.time_step_reason = "with membrane; specimen alone " + fmt("%.4g", dt_specimen) + " s";
  in.description = "membrane: " + std::to_string(hex.balls_per_ring) + " balls per ring x " +
                   std::to_string(hex.rows + 2 * hex.extension_rows) + " rows = " + std::to_string(count_) + " balls, r = " +
                   fmt("%.5g", hex.ball_radius) + " m, R = " + fmt("%.5g", hex.radius) + " m (R/r = " + fmt("%.2f", hex.ratio) +
                   "), " + (touching ? "touching the outermost particle (" + fmt("%.5g", outer) + " m)" : "at R_wall + " + fmt("%.3g", mp.gap) + " r") +
                   ", " + std::to_string(edges.size()) + " bonds, " +
                   (area ? "with the area term: Kn = " + fmt("%.5g", bond.normal_stiffness) + " N/m (boundary bonds half), Ks = 0, kA = " +
                               fmt("%.5g", area_terms_.front().area_stiffness) + " N/m on " + std::to_string(area_terms_.size()) + " triangles"
                         : "Kn = " + fmt("%.5g", bond.normal_stiffness) + " N/m, Ks = " + fmt("%.5g", bond.shear_stiffness) + " N/m (Eq. 25)") +
                   ", mass scale " + fmt("%.4g", scale) +
                   (mp.auto_density ? " (automatic)" : "") + ", " + std::to_string(band_.size()) + " clamped band balls, self-contact kn " +
                   fmt("%.5g", self_contact.normal_stiffness) + " N/m (membrane.self_contact = \"" + mp.self_contact + "\")";
  in.triangles = triangles_;
  in.ball_radius = ball_radius_;
  return in;
}

double BallMembrane::raise_membrane_mass(double dt_specimen) {
  dem::DemSystem& d = ctx_.dem;
  double total = 1.0;
  for (int iteration = 0; iteration < 4; ++iteration) {
    const double before = d.critical_time_step();
    if (before >= 0.98 * dt_specimen) break;
    const double factor = std::pow(dt_specimen / before, 2) * 1.05;
    scale_membrane_mass(factor);
    const double after = d.critical_time_step();
    if (after < 1.01 * before) {  // not the membrane's mass: undo
      scale_membrane_mass(1.0 / factor);
      d.critical_time_step();
      break;
    }
    total *= factor;
  }
  const double now = d.critical_time_step();
  if (now < 0.98 * dt_specimen) {
    ctx_.note("the time step is limited by the specimen-membrane contacts (membrane.contact_normal_stiffness = " +
              fmt("%.4g", ctx_.c.membrane.contact_normal_stiffness) + " N/m on particles touching several membrane balls), not by the "
              "membrane's mass: critical estimate " + fmt("%.4g", now) + " s vs " + fmt("%.4g", dt_specimen) + " s for the specimen alone");
  }
  return total;
}

// A bond at 4x its rest length (300 % strain, far past the linear membrane the bonds stand for) is a
// ball torn out: seen when a sphere pushed a ball through the layer above it and Eq. 27 on the
// inverted cells then pushed it outward; stopped here rather than at a nonsense volume rows later.
void BallMembrane::check(std::int64_t step) {
  constexpr double torn_stretch = 4.0;
  const dem::Particles& p = ctx_.dem.particles();
  const dem::Bond* worst = nullptr;
  double stretch = 0.0;
  for (const dem::Bond& b : ctx_.dem.bonds()) {
    if (b.broken || b.i < first_ || !(b.rest_length > 0.0)) continue;
    const double s = (p.position[b.i] - p.position[b.j]).norm() / b.rest_length;
    if (!(s <= stretch)) stretch = s, worst = &b;  // NaN counts as torn
  }
  if (worst == nullptr || stretch <= torn_stretch) return;
  const Vec3& x = p.position[worst->i];
  throw Error("ball membrane torn at step " + std::to_string(step) + ": the bond of membrane balls " + std::to_string(worst->i - first_) +
              " and " + std::to_string(worst->j - first_) + " (at z = " + fmt("%.4g", x.z()) + " m, " + fmt("%.4g", std::hypot(x.x(), x.y())) +
              " m from the axis) is " + fmt("%.3g", stretch) + " x its rest length (limit " + fmt("%.3g", torn_stretch) +
              "); with membrane.self_contact = \"" + ctx_.c.membrane.self_contact + "\"" +
              (ctx_.c.membrane.self_contact == "bond" ? " a sphere can push a ball through the layer above it: \"particle\" stops that" : "") +
              " (docs/membrane_self_contact.md)");
}

void BallMembrane::scale_membrane_mass(double factor) {
  dem::Particles& p = ctx_.dem.particles();
  for (int k = 0; k < count_; ++k) {
    p.mass[first_ + k] *= factor;
    p.inertia[first_ + k] *= factor;
  }
  ctx_.dem.invalidate_neighbours();
}

std::vector<Vec3> BallMembrane::membrane_positions() const {
  if (count_ == 0) return {};
  const auto& x = ctx_.dem.particles().position;
  return {x.begin() + first_, x.begin() + first_ + count_};
}

void BallMembrane::free_all_nodes() {
  dem::Particles& p = ctx_.dem.particles();
  for (int k = 0; k < count_; ++k) p.fixity[first_ + k] = 0;
}

void BallMembrane::clamp(int k, const Vec3& velocity) {
  dem::Particles& p = ctx_.dem.particles();
  p.fixity[first_ + k] = dem::fix_translation;
  p.prescribed_velocity[first_ + k] = velocity;
}

void BallMembrane::apply_pressure(std::vector<Vec3> forces) {
  auto& ext = ctx_.dem.particles().external_force;
  for (int k = 0; k < count_; ++k) ext[first_ + k] = forces[k];
}

// Specimen-ball contacts: the ball is the second of the pair (higher index), its force the opposite of the particle's.
std::vector<Vec3> BallMembrane::membrane_contact_forces() const {
  std::vector<Vec3> f(count_, Vec3::Zero());
  for (const dem::ContactView& c : ctx_.dem.contacts()) {
    if (c.i >= ctx_.cell.specimen || c.j < first_) continue;
    f[c.j - first_] -= c.normal_force * c.normal + c.shear_force;
  }
  return f;
}

double BallMembrane::outward_contact_force() const {
  const auto& x = ctx_.dem.particles().position;
  double sum = 0.0;
  for (const dem::ContactView& c : ctx_.dem.contacts()) {
    if (c.i >= ctx_.cell.specimen || c.j < first_) continue;
    const Vec3 on_membrane = -(c.normal_force * c.normal + c.shear_force);
    const Vec3 er(x[c.j].x(), x[c.j].y(), 0.0);
    if (er.norm() > 0.0) sum += on_membrane.dot(er.normalized());
  }
  return sum;
}

void BallMembrane::register_area_terms() {
  area_registration_.reset();
  if (area_terms_.empty()) return;
  area_node_stiffness_ = dem::area_term_node_stiffness(area_terms_, count_);
  area_registration_ = ctx_.dem.add_force_contributor(
      "membrane area term", [this](dem::Particles& p, double) { dem::add_area_term_forces(area_terms_, p.position, p.force, first_); },
      0, [this](const dem::Particles&, std::vector<double>& k) {
        for (int n = 0; n < count_; ++n) k[first_ + n] += area_node_stiffness_[n];
      });
}

// One row per triangle: nodes, rest lengths, rest area, edge shares, area stiffness, couplings.
constexpr std::size_t area_term_columns = 14;

void BallMembrane::save_own(BoundaryState& s) const {
  s.put("first_particle", double(first_));
  s.put("node_count", double(count_));
  s.put("membrane_radius", membrane_radius_);
  s.put("ball_radius", ball_radius_);
  BoundaryState::Table table{area_term_columns, {}};
  for (const dem::AreaTerm& t : area_terms_) {
    for (int n : t.nodes) table.values.push_back(n);
    for (double v : t.rest_length) table.values.push_back(v);
    table.values.push_back(t.rest_area);
    for (double v : t.edge_stiffness) table.values.push_back(v);
    table.values.push_back(t.area_stiffness);
    for (double v : t.coupling) table.values.push_back(v);
  }
  s.put("area_terms", std::move(table));
}

void BallMembrane::restore_own(const BoundaryState& s) {
  first_ = static_cast<int>(s.scalar("first_particle"));
  count_ = static_cast<int>(s.scalar("node_count"));
  membrane_radius_ = s.scalar("membrane_radius");
  ball_radius_ = s.scalar("ball_radius");
  area_terms_.clear();
  if (s.tables().count("area_terms")) {  // older checkpoints have none: no area term
    const std::vector<double>& v = s.table("area_terms", area_term_columns).values;
    for (std::size_t row = 0; row + area_term_columns <= v.size(); row += area_term_columns) {
      dem::AreaTerm t;
      const double* x = v.data() + row;
      for (int k = 0; k < 3; ++k) {
        t.nodes[k] = static_cast<int>(x[k]);
        t.rest_length[k] = x[3 + k];
        t.edge_stiffness[k] = x[7 + k];
        t.coupling[k] = x[11 + k];
      }
      t.rest_area = x[6];
      t.area_stiffness = x[10];
      area_terms_.push_back(t);
    }
  }
  register_area_terms();
}

}  // namespace flexmem::triaxial
