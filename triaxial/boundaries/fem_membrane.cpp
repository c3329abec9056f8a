#include "triaxial/boundaries/fem_membrane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coupling/coupled_membrane_system.hpp"
#include "coupling/membrane_contact.hpp"
#include "fem/explicit_membrane.hpp"
#include "meshes/hex_cylinder.hpp"
#include "triaxial/run_detail.hpp"

namespace flexmem::triaxial {

using dem::Vec3;
using triaxial_detail::fmt;

namespace {

fem::ExplicitMembraneParams membrane_params(const TriaxialCase& c, double mass_scaling) {
  const MembraneParameters& mp = c.membrane;
  fem::ExplicitMembraneParams params;
  params.material = {mp.young_modulus, mp.poisson, mp.thickness};
  params.law = fem::membrane_law(mp.fem_law);
  params.density = mp.density;
  params.mass_scaling = mass_scaling;
  params.local_damping = mp.local_damping;  // as for the membrane balls: a like-for-like comparison
  params.threads = static_cast<int>(c.run.threads);
  params.bending = mp.bending;
  return params;
}

coupling::MembraneContactParams contact_params(const TriaxialCase& c) {
  const MembraneParameters& mp = c.membrane;
  coupling::MembraneContactParams p;
  p.law = triaxial_detail::linear_law(mp.contact_normal_stiffness, mp.contact_shear_stiffness, mp.contact_friction,
                                      mp.contact_damping_ratio);
  p.surface_offset = 0.5 * mp.thickness;     // m
  p.skin = 0.05 * c.specimen.radius_min;     // m: a thin skin keeps the candidate lists short; rebuilds are cheap
  p.threads = static_cast<int>(c.run.threads);
  return p;
}

// Mass scaling that keeps the membrane from limiting the step below `dt_target`: its element
// estimate and a node held by three contact springs of `contact_stiffness` (the same bound as
// for the ball membrane), with 5 % margin; >= 1.
double mass_scaling(const meshes::SurfaceMesh& mesh, const fem::ExplicitMembraneParams& params, double contact_stiffness,
                    double dt_target) {
  fem::ExplicitMembraneParams unit = params;
  unit.mass_scaling = 1.0;
  const fem::ExplicitMembrane probe(mesh, unit);
  const double dt_elements = probe.critical_time_step();
  double lightest = std::numeric_limits<double>::infinity();
  for (double m : probe.masses())
    if (m > 0.0) lightest = std::min(lightest, m);
  double scale = 1.0;
  if (dt_elements < dt_target) scale = std::max(scale, std::pow(dt_target / dt_elements, 2));
  // sqrt(2 m / 3k) >= dt_target  (three springs on the lightest node)
  if (contact_stiffness > 0.0) scale = std::max(scale, dt_target * dt_target * 3.0 * contact_stiffness / (2.0 * lightest));
  return scale > 1.0 ? 1.05 * scale : 1.0;
}

}  // namespace

// The membrane, its contacts and the coupled loop; the DEM registers its "membrane contacts" force contributor here.
struct FemMembrane::Model {
  Model(dem::DemSystem& dem, const meshes::SurfaceMesh& mesh, const fem::ExplicitMembraneParams& params,
        const coupling::MembraneContactParams& contact, double max_particle_radius)
      : reference(mesh.nodes),
        membrane(mesh, params),
        contacts(mesh, contact, max_particle_radius),
        coupled(dem, membrane, contacts),
        pressure(mesh.nodes.size(), Vec3::Zero()) {
    coupled.set_membrane_loads([this](fem::ExplicitMembrane& m) {
      auto& f = m.external_force();
      for (std::size_t k = 0; k < f.size(); ++k) f[k] += pressure[k];
    });
  }
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  std::vector<Vec3> reference;  // stress-free node positions (the installed mesh)
  fem::ExplicitMembrane membrane;
  coupling::MembraneContacts contacts;
  coupling::CoupledMembraneSystem coupled;
  std::vector<Vec3> pressure;  // N per node, the last Eq. 27 update
};

FemMembrane::FemMembrane(const BoundaryContext& ctx) : MembraneBoundary(ctx) {}
FemMembrane::~FemMembrane() = default;

// Same hex mesh as the ball membrane, held fixed while the specimen settles against it.
Installation FemMembrane::install() {
  const TriaxialCase& c = ctx_.c;
  const MembraneParameters& mp = c.membrane;
  dem::DemSystem& d = ctx_.dem;
  const bool touching = handover();
  if (!touching) remove_cylinder_wall();
  // Handover: the flat triangles' contact surface (t / 2 inside) rests on the outermost particle; the
  // triangles lie inside the node circle by up to the sagitta of their edges, so R is raised by it.
  // gap: mid-surface at R_wall + t / 2 (the contact surface cuts into the particles by that sagitta).
  const double r_req = membrane_ball_radius(c);
  meshes::CylinderSpec spec;
  spec.radius = (touching ? outermost_particle() : wall_radius(d, ctx_.cell)) + 0.5 * mp.thickness;
  spec.height = top() - bottom();
  spec.ball_radius = r_req;
  spec.extension = mp.extension;
  meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  if (touching) {
    double inner = hex.radius;
    for (const auto& e : meshes::unique_edges(hex.mesh)) {
      const Vec3 mid = 0.5 * (hex.mesh.nodes[e.nodes[0]] + hex.mesh.nodes[e.nodes[1]]);
      inner = std::min(inner, std::hypot(mid.x(), mid.y()));
    }
    spec.radius += hex.radius - inner;
    hex = meshes::make_hex_cylinder(spec);
  }
  meshes::SurfaceMesh mesh = hex.mesh;
  for (auto& x : mesh.nodes) x.z() += bottom();
  triangles_ = mesh.triangles;

  const double dt_specimen = d.critical_time_step();
  const double contact_k = std::max(mp.contact_normal_stiffness, mp.contact_shear_stiffness);
  mass_scale_ = mp.auto_density ? mass_scaling(mesh, membrane_params(c, 1.0), contact_k, dt_specimen) : 1.0;
  model_ = std::make_unique<Model>(d, mesh, membrane_params(c, mass_scale_), contact_params(c), c.specimen.radius_max);
  for (int k = 0; k < node_count(); ++k) model_->membrane.prescribe_velocity(k, Vec3::Zero());  // held
  find_bands(mesh.nodes);
  if (touching) begin_handover();
  double mass = 0.0;
  for (double m : model_->membrane.masses()) mass += m;
  const double edge = 2.0 * hex.ball_radius;
  if (c.specimen.radius_min < edge) {
    ctx_.note("warning: FEM membrane elements (edge " + fmt("%.4g", edge) + " m) are larger than the smallest particle radius " +
              fmt("%.4g", c.specimen.radius_min) + " m (ratio " + fmt("%.3g", c.specimen.radius_min / edge) +
              "): the membrane cannot follow the particles between its nodes; raise membrane.ratio");
  }
  Installation in;
  in.settles = true;
  in.time_step_reason = "with FEM membrane; specimen alone " + fmt("%.4g", dt_specimen) + " s, membrane elements " +
                        fmt("%.4g", model_->membrane.critical_time_step()) + " s";
  in.description = "FEM membrane: " + std::to_string(hex.balls_per_ring) + " nodes per ring x " +
                   std::to_string(hex.rows + 2 * hex.extension_rows) + " rows = " + std::to_string(node_count()) + " nodes, " +
                   std::to_string(mesh.triangles.size()) + (mp.bending ? " SVK + DKT triangles (plate bending, nodal rotations; edge " : " SVK triangles (edge ") + fmt("%.5g", edge) + " m), mid-surface R = " +
                   fmt("%.5g", hex.radius) + " m (contact surface at " + fmt("%.5g", hex.radius - 0.5 * mp.thickness) +
                   " m, " + (touching ? "touching the outermost particle" : "at R_wall") + "), mass scale " + fmt("%.4g", mass_scale_) + (mp.auto_density ? " (automatic)" : "") + ", membrane mass " +
                   fmt("%.4g", mass) + " kg, " + std::to_string(band_.size()) + " clamped band nodes";
  in.triangles = triangles_;
  in.ball_radius = hex.ball_radius;
  return in;
}

void FemMembrane::step(double dt) { model_->coupled.step(dt); }
double FemMembrane::critical_time_step() { return model_->coupled.critical_time_step(); }
double FemMembrane::kinetic_energy() const { return model_ ? model_->membrane.kinetic_energy() : 0.0; }

std::vector<Vec3> FemMembrane::membrane_positions() const {
  return model_ ? model_->membrane.positions() : std::vector<Vec3>{};
}

std::vector<Vec3> FemMembrane::membrane_contact_forces() const {
  if (!model_) return {};
  const std::vector<Vec3>& f = model_->coupled.contact_reactions();
  // Before the coupled system's first force evaluation no contact has pushed yet.
  return f.empty() ? std::vector<Vec3>(model_->membrane.positions().size(), Vec3::Zero()) : f;
}

double FemMembrane::containment_radius() const {
  double widest = 0.0;
  for (const Vec3& n : model_->membrane.positions()) widest = std::max(widest, std::hypot(n.x(), n.y()));
  return widest;
}

void FemMembrane::check(std::int64_t step) {
  model_->membrane.check_elements(step);
  const int folded = model_->membrane.folded_elements();
  if (folded > 2 * reported_folds_) {  // wrinkles where the membrane meets the platens: worth knowing, not an error
    ctx_.note("FEM membrane: " + std::to_string(folded) + " of " + std::to_string(triangles_.size()) +
              " elements folded over (normal turned > 90 degrees) at step " + std::to_string(step));
    reported_folds_ = folded;
  }
}

int FemMembrane::node_count() const { return static_cast<int>(model_->membrane.positions().size()); }
Vec3 FemMembrane::node(int k) const { return model_->membrane.positions()[k]; }
Vec3 FemMembrane::node_force(int k) const { return model_->membrane.force()[k]; }

void FemMembrane::free_all_nodes() {
  for (int k = 0; k < node_count(); ++k) model_->membrane.release(k);
}

// Clamped: all three components prescribed.
void FemMembrane::clamp(int k, const Vec3& velocity) { model_->membrane.prescribe_velocity(k, velocity); }

void FemMembrane::apply_pressure(std::vector<Vec3> forces) { model_->pressure = std::move(forces); }

double FemMembrane::outward_contact_force() const {
  const auto& x = model_->membrane.positions();
  const auto& f = model_->coupled.contact_reactions();
  double sum = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Vec3 er(x[k].x(), x[k].y(), 0.0);
    const double n = er.norm();
    if (n > 0.0) sum += f[k].dot(er) / n;
  }
  return sum;
}

void FemMembrane::save_own(BoundaryState& s) const {
  const fem::ExplicitMembraneState m = model_->membrane.state();
  const coupling::MembraneContactState c = model_->contacts.state();
  const coupling::CoupledMembraneState cs = model_->coupled.state();
  s.put("mass_scale", mass_scale_);
  s.put("reference", model_->reference);
  s.put("position", m.position);
  s.put("velocity", m.velocity);
  s.put("force", m.force);
  s.put("prescribed_velocity", m.prescribed_velocity);
  BoundaryState::Table axes{3, {}};
  for (const auto& a : m.prescribed)
    for (bool b : a) axes.values.push_back(b ? 1.0 : 0.0);
  s.put("prescribed", std::move(axes));
  if (model_->membrane.bending()) {  // only then: the state of a run without bending is unchanged
    BoundaryState::Table rotation{4, {}}, held{1, {}};
    for (const auto& q : m.rotation)
      for (double v : {q.w(), q.x(), q.y(), q.z()}) rotation.values.push_back(v);
    for (char h : m.rotation_held) held.values.push_back(h ? 1.0 : 0.0);
    s.put("rotation", std::move(rotation));
    s.put("spin", m.spin);
    s.put("moment", m.moment);
    s.put("rotation_held", std::move(held));
  }
  s.put("bins_built_at", c.bins_built_at);
  s.put("history_particle", c.history_particle);
  s.put("history_point", c.history_point);
  s.put("history_shear", c.history_shear);
  s.put("contact_reactions", cs.contact_reactions);
  s.put("started", cs.started ? 1.0 : 0.0);
  s.put("strain_energy", cs.strain_energy);
  s.put("pressure_forces", model_->pressure);
}

// The model rebuilt on the installed mesh, then its evolving state put back.
void FemMembrane::restore_own(const BoundaryState& s) {
  const TriaxialCase& c = ctx_.c;
  mass_scale_ = s.scalar("mass_scale");
  meshes::SurfaceMesh mesh;
  mesh.nodes = s.vectors("reference");
  mesh.triangles = triangles_;
  model_ = std::make_unique<Model>(ctx_.dem, mesh, membrane_params(c, mass_scale_), contact_params(c), c.specimen.radius_max);
  fem::ExplicitMembraneState m;
  m.position = s.vectors("position");
  m.velocity = s.vectors("velocity");
  m.force = s.vectors("force");
  m.prescribed_velocity = s.vectors("prescribed_velocity");
  const std::vector<double>& axes = s.table("prescribed", 3).values;
  m.prescribed.resize(axes.size() / 3);
  for (std::size_t k = 0; k < axes.size(); ++k) m.prescribed[k / 3][k % 3] = axes[k] != 0.0;
  if (model_->membrane.bending()) {
    const std::vector<double>& q = s.table("rotation", 4).values;
    for (std::size_t k = 0; k + 3 < q.size(); k += 4) m.rotation.emplace_back(q[k], q[k + 1], q[k + 2], q[k + 3]);
    m.spin = s.vectors("spin");
    m.moment = s.vectors("moment");
    for (double h : s.table("rotation_held", 1).values) m.rotation_held.push_back(h != 0.0 ? 1 : 0);
  }
  coupling::MembraneContactState contacts;
  contacts.bins_built_at = s.vectors("bins_built_at");
  contacts.history_particle = s.integers("history_particle");
  contacts.history_point = s.vectors("history_point");
  contacts.history_shear = s.vectors("history_shear");
  coupling::CoupledMembraneState coupled;
  coupled.contact_reactions = s.vectors("contact_reactions");
  coupled.started = s.scalar("started") != 0.0;
  coupled.strain_energy = s.scalar("strain_energy");
  model_->membrane.set_state(m);
  model_->contacts.set_state(contacts);
  model_->coupled.set_state(coupled);
  const std::vector<Vec3> pressure = s.vectors("pressure_forces");
  if (pressure.size() == model_->pressure.size()) model_->pressure = pressure;
}

}  // namespace flexmem::triaxial
