#include "triaxial/case.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "dem/area_term.hpp"
#include "dem/membrane_stiffness.hpp"
#include "dem/walls.hpp"
#include "fem/membrane_law.hpp"
#include "triaxial/lateral_boundary.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }

// Shortest text that reads back to the same double (a resumed run must see the identical case),
// in plain decimals for the magnitudes of a case file and in exponent form otherwise.
std::string number(double v) {
  char buf[64];
  const double a = std::abs(v);
  if (std::isfinite(v) && a >= 1e-5 && a < 1e16) {
    for (int digits = 0; digits <= 25; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*f", digits, v);
      if (std::strtod(buf, nullptr) == v) return buf;
    }
  }
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

std::vector<Parameter> make_table() {
  std::vector<Parameter> t;
  auto add = [&](std::string key, std::string unit, Range range, std::string doc, auto accessor,
                 std::vector<std::string> choices = {}) {
    t.push_back({std::move(key), std::move(unit), std::move(doc), range, std::move(choices),
                 [accessor](TriaxialCase& c) -> ValueRef { return accessor(c); }});
  };
  // [run]
  add("run.name", "", {}, "label of the run, written to the outputs", [](TriaxialCase& c) { return &c.run.name; });
  add("run.seed", "-", closed(0, 9.0e15), "random seed of the specimen generation (same seed, same result)",
      [](TriaxialCase& c) { return &c.run.seed; });
  add("run.timestep_fraction", "-", closed(0, 1), "time step as a fraction of the critical estimate (used when run.timestep = 0); 0 = the default of run.dashpots: 0.65 implicit, 0.25 half_step",
      [](TriaxialCase& c) { return &c.run.timestep_fraction; });
  add("run.timestep", "s", closed(0, 1), "fixed time step; 0 = automatic; an error if above the stable limit",
      [](TriaxialCase& c) { return &c.run.timestep; });
  add("run.threads", "-", closed(0, 1024), "OpenMP threads; 0 = automatic, the fastest of all available, half of them, ..., 1, timed while running (results do not depend on it)",
      [](TriaxialCase& c) { return &c.run.threads; });
  add("run.dashpots", "", {}, "implicit: contact and bond dashpots corrected towards the end-of-step velocity, which lifts the stable step; half_step: read at the half-step velocity, as LAMMPS (docs/time_step.md)",
      [](TriaxialCase& c) { return &c.run.dashpots; }, {"implicit", "half_step"});
  // [test]
  add("test.boundary", "", {}, "lateral boundary: bonded-ball membrane, FEM membrane on the same mesh, or servo-controlled rigid cylinder",
      [](TriaxialCase& c) { return &c.test.boundary; }, lateral_boundary_names());
  add("test.confining_stress", "Pa", open_closed(0, 1e8), "sigma_3: consolidation stress and cell pressure (Table 1)",
      [](TriaxialCase& c) { return &c.test.confining_stress; });
  add("test.platen_speed", "m/s", open_closed(0, 10), "speed of each platen towards the other while shearing (§6.1)",
      [](TriaxialCase& c) { return &c.test.platen_speed; });
  add("test.final_axial_strain", "-", open_closed(0, 0.5), "shearing stops at this logarithmic axial strain (Eq. 30, §6.1)",
      [](TriaxialCase& c) { return &c.test.final_axial_strain; });
  // [specimen]
  add("specimen.diameter", "m", open_closed(0, 10), "diameter of the rigid cylinder the specimen is generated in (Table 1)",
      [](TriaxialCase& c) { return &c.specimen.diameter; });
  add("specimen.height", "m", open_closed(0, 10), "height of the generation cylinder, platen to platen (Table 1)",
      [](TriaxialCase& c) { return &c.specimen.height; });
  add("specimen.particle_count", "-", closed(0, 1e7), "number of spheres; 0 = from specimen.porosity",
      [](TriaxialCase& c) { return &c.specimen.particle_count; });
  add("specimen.porosity", "-", closed(0.3, 0.9), "porosity of the generated packing in the generation cylinder (sets the count when particle_count = 0)",
      [](TriaxialCase& c) { return &c.specimen.porosity; });
  add("specimen.radius_min", "m", open_closed(0, 1), "smallest sphere radius (radii uniform in [min, max]; Table 2 ~3.5 mm, see docs/paper_errata.md)",
      [](TriaxialCase& c) { return &c.specimen.radius_min; });
  add("specimen.radius_max", "m", open_closed(0, 1), "largest sphere radius", [](TriaxialCase& c) { return &c.specimen.radius_max; });
  add("specimen.density", "kg/m^3", open_closed(0, 1e5), "particle density (Table 2)", [](TriaxialCase& c) { return &c.specimen.density; });
  add("specimen.normal_stiffness", "N/m", open_closed(0, 1e12), "particle-particle contact normal stiffness kn (Table 2)",
      [](TriaxialCase& c) { return &c.specimen.normal_stiffness; });
  add("specimen.shear_stiffness", "N/m", closed(0, 1e12), "particle-particle contact shear stiffness ks (Table 2)",
      [](TriaxialCase& c) { return &c.specimen.shear_stiffness; });
  add("specimen.friction", "-", closed(0, 10), "particle-particle friction coefficient while shearing (Table 2)",
      [](TriaxialCase& c) { return &c.specimen.friction; });
  add("specimen.consolidation_friction", "-", closed(0, 10), "particle-particle friction during generation and consolidation (lower = denser specimen)",
      [](TriaxialCase& c) { return &c.specimen.consolidation_friction; });
  add("specimen.preparation", "", {}, "\"loose\": generated and consolidated at specimen.friction (contractive, §6.3); \"dense\": at specimen.consolidation_friction",
      [](TriaxialCase& c) { return &c.specimen.preparation; }, {"dense", "loose"});
  add("specimen.damping_ratio", "-", closed_open(0, 1), "critical damping ratio of particle-particle contacts (Table 2)",
      [](TriaxialCase& c) { return &c.specimen.damping_ratio; });
  add("specimen.local_damping", "-", closed_open(0, 1), "Cundall local damping of the specimen particles",
      [](TriaxialCase& c) { return &c.specimen.local_damping; });
  // [walls]
  add("walls.normal_stiffness", "N/m", open_closed(0, 1e12), "wall-particle normal stiffness (platens and rigid cylinder)",
      [](TriaxialCase& c) { return &c.walls.normal_stiffness; });
  add("walls.shear_stiffness", "N/m", closed(0, 1e12), "wall-particle shear stiffness", [](TriaxialCase& c) { return &c.walls.shear_stiffness; });
  add("walls.platen_friction", "-", closed(0, 10), "platen-particle friction (end restraint)", [](TriaxialCase& c) { return &c.walls.platen_friction; });
  add("walls.preparation_platen_friction", "-", closed(-1, 10),
      "platen-particle friction in generation and consolidation; -1 = walls.platen_friction (from the installation of the lateral boundary on, the platens have walls.platen_friction)",
      [](TriaxialCase& c) { return &c.walls.preparation_platen_friction; });
  add("walls.cylinder_friction", "-", closed(0, 10), "rigid cylinder-particle friction", [](TriaxialCase& c) { return &c.walls.cylinder_friction; });
  add("walls.damping_ratio", "-", closed_open(0, 1), "critical damping ratio of wall-particle contacts (the servos read the contact force: keep 0)",
      [](TriaxialCase& c) { return &c.walls.damping_ratio; });
  add("walls.cylinder_servo_integral_steps", "steps", closed(0, 1e9),
      "time constant of the rigid cylinder servo's integral term in shear, which removes the proportional servo's lag behind "
      "the expanding specimen (its sigma_3 error grows with the time step); 0 = proportional only, else >= 4 / consolidation.servo_relaxation",
      [](TriaxialCase& c) { return &c.walls.cylinder_servo_integral_steps; });
  // [consolidation]
  add("consolidation.stress_tolerance", "-", open_closed(0, 0.5), "consolidated when every wall stress is within this relative error of sigma_3",
      [](TriaxialCase& c) { return &c.consolidation.stress_tolerance; });
  add("consolidation.unbalanced_force_ratio", "-", open_closed(0, 1), "and the mean unbalanced force over the mean contact force is below this",
      [](TriaxialCase& c) { return &c.consolidation.unbalanced_force_ratio; });
  add("consolidation.servo_relaxation", "-", open_closed(0, 1), "servo gain: fraction of the wall stress error removed per step",
      [](TriaxialCase& c) { return &c.consolidation.servo_relaxation; });
  add("consolidation.servo_max_velocity", "m/s", open_closed(0, 100), "speed limit of the servo walls",
      [](TriaxialCase& c) { return &c.consolidation.servo_max_velocity; });
  add("consolidation.max_steps", "steps", closed(1, 1e12), "an error if sigma_3 is not reached within this many steps",
      [](TriaxialCase& c) { return &c.consolidation.max_steps; });
  add("consolidation.check_interval", "steps", closed(1, 1e9), "steps between convergence checks",
      [](TriaxialCase& c) { return &c.consolidation.check_interval; });
  add("consolidation.growth_steps", "steps", closed(0, 1e9), "steps over which the radii grow from their placement size to full size (radius expansion)",
      [](TriaxialCase& c) { return &c.consolidation.growth_steps; });
  // [membrane]
  add("membrane.young_modulus", "Pa", open_closed(0, 1e12), "E of the latex membrane (§6.1)", [](TriaxialCase& c) { return &c.membrane.young_modulus; });
  add("membrane.poisson", "-", open_closed(-1, 0.5), "nu of the membrane; the ball membrane takes nu < 0.5 with its area term (nu <= 1/3 without: Eq. 25, Ks < 0 above), the FEM membrane up to 0.5",
      [](TriaxialCase& c) { return &c.membrane.poisson; });
  add("membrane.area_term", "", {}, "ball membrane: per-triangle area term (docs/area_term.md), auto = on for nu > 1/3 (the hex lattice is regular); the FEM membrane takes auto or off",
      [](TriaxialCase& c) { return &c.membrane.area_term; }, {"auto", "on", "off"});
  add("membrane.thickness", "m", open_closed(0, 0.1), "membrane thickness t (§6.1, Table 3)", [](TriaxialCase& c) { return &c.membrane.thickness; });
  add("membrane.ratio", "-", closed(2, 1000), "R / r of the membrane balls (§4.6: >= 35 for < 5 % error), used when ball_radius = 0; the FEM membrane uses the same mesh (node spacing 2r)",
      [](TriaxialCase& c) { return &c.membrane.ratio; });
  add("membrane.ball_radius", "m", closed(0, 1), "membrane ball radius r; 0 = R / ratio", [](TriaxialCase& c) { return &c.membrane.ball_radius; });
  add("membrane.gap", "-", open_closed(0, 2), "ball centres at R = R_wall + gap r (§5.1: 0.9-0.95)", [](TriaxialCase& c) { return &c.membrane.gap; });
  add("membrane.extension", "m", closed(0, 10), "membrane length beyond each platen (clamped bands); rounded to whole rows",
      [](TriaxialCase& c) { return &c.membrane.extension; });
  add("membrane.density", "kg/m^3", open_closed(0, 1e6), "membrane ball density (Table 2); for fem the membrane material density (nodal masses rho t A / 3)", [](TriaxialCase& c) { return &c.membrane.density; });
  add("membrane.auto_density", "", {}, "raise the membrane's inertial mass (balls or FEM nodes) so it does not limit the time step (§3.3.2)",
      [](TriaxialCase& c) { return &c.membrane.auto_density; });
  add("membrane.damping_ratio", "-", closed_open(0, 1), "critical damping ratio of the membrane bonds (Table 2: 0)",
      [](TriaxialCase& c) { return &c.membrane.damping_ratio; });
  add("membrane.local_damping", "-", closed_open(0, 1), "Cundall local damping of the membrane balls or FEM nodes (Table 2 has no viscous damping; with none the membrane rings after release)",
      [](TriaxialCase& c) { return &c.membrane.local_damping; });
  add("membrane.contact_normal_stiffness", "N/m", open_closed(0, 1e12), "membrane-particle contact normal stiffness (ball-ball, or sphere-triangle for fem)",
      [](TriaxialCase& c) { return &c.membrane.contact_normal_stiffness; });
  add("membrane.contact_shear_stiffness", "N/m", closed(0, 1e12), "membrane ball-particle contact shear stiffness",
      [](TriaxialCase& c) { return &c.membrane.contact_shear_stiffness; });
  add("membrane.contact_friction", "-", closed(0, 10), "membrane ball-particle friction (Table 2: 0)",
      [](TriaxialCase& c) { return &c.membrane.contact_friction; });
  add("membrane.contact_damping_ratio", "-", closed_open(0, 1), "critical damping ratio of membrane ball-particle contacts",
      [](TriaxialCase& c) { return &c.membrane.contact_damping_ratio; });
  add("membrane.self_contact", "", {}, "ball membrane: contact of two non-bonded membrane balls (a fold touching itself): particle = membrane.contact_normal_stiffness and membrane.contact_damping_ratio, frictionless; bond = the bonds' normal stiffness, undamped (the paper's linear contact-bond model: at sigma_3 = 100 kPa a particle pushes a ball through the layer above it, docs/membrane_self_contact.md)",
      [](TriaxialCase& c) { return &c.membrane.self_contact; }, {"particle", "bond"});
  add("membrane.pressure_interval", "steps", closed(1, 1e6), "steps between recomputing the Eq. 27 pressure forces (follower load)",
      [](TriaxialCase& c) { return &c.membrane.pressure_interval; });
  add("membrane.pressure_surface", "", {}, "where Eq. 27 acts: the contact surface (nodes moved by the ball radius or t/2 to the specimen side: effective sigma_3 = applied) or the nodes (ball centres: (1 + r/R) too high)",
      [](TriaxialCase& c) { return &c.membrane.pressure_surface; }, {"contact", "nodes"});
  add("membrane.placement", "", {}, "installation: handover = touching the outermost particle (no pre-load), free under pressure while the cylinder servo hands its load over; gap = fixed at R_wall + gap r (ball) / R_wall + t/2 (fem), cylinder removed",
      [](TriaxialCase& c) { return &c.membrane.placement; }, {"handover", "gap"});
  add("membrane.fem_law", "", {}, "FEM membrane: large-strain law, svk = St Venant-Kirchhoff (stiffens in stretch: uniaxial nominal stress E lambda (lambda^2 - 1) / 2), biot = nominal stress linear in the stretch (E (lambda - 1)), as the ball membrane's linear bonds; equal at small strain; the ball membrane's bonds and the rigid wall do not use it (the snapshot tension fields of either membrane do)",
      [](TriaxialCase& c) { return &c.membrane.fem_law; }, fem::membrane_law_names());
  add("membrane.bending", "", {}, "FEM membrane only: DKT plate bending (stiffness E t^3 / 12 (1 - nu^2)) with nodal rotations, the explicit counterpart of the static CST + DKT shell (docs/explicit_bending.md); false = membrane forces only",
      [](TriaxialCase& c) { return &c.membrane.bending; });
  // [settle]
  add("settle.unbalanced_force_ratio", "-", open_closed(0, 1), "a settle stage ends when the unbalanced force ratio is below this",
      [](TriaxialCase& c) { return &c.settle.unbalanced_force_ratio; });
  add("settle.stress_tolerance", "-", open_closed(0, 0.5), "release stage: also wait until both platen stresses are within this relative error of sigma_3",
      [](TriaxialCase& c) { return &c.settle.stress_tolerance; });
  add("settle.min_steps", "steps", closed(0, 1e12), "at least this many steps per settle stage", [](TriaxialCase& c) { return &c.settle.min_steps; });
  add("settle.max_steps", "steps", closed(1, 1e12), "at most this many steps per settle stage (then a warning)",
      [](TriaxialCase& c) { return &c.settle.max_steps; });
  add("settle.sigma3_tolerance", "-", open_closed(0, 1), "release stage: also wait until the measured sigma_3 is within this relative error of the applied",
      [](TriaxialCase& c) { return &c.settle.sigma3_tolerance; });
  add("settle.volume_rate", "-", open_closed(0, 1e6), "release stage: also wait until the rate of eps_v (Eq. 28 volume, over settle.rate_steps) is below this fraction of the shearing rate 2 v / H",
      [](TriaxialCase& c) { return &c.settle.volume_rate; });
  add("settle.rate_steps", "steps", closed(1, 1e12), "release stage: the volume rate is measured over this many steps (rounded up to history rows)",
      [](TriaxialCase& c) { return &c.settle.rate_steps; });
  add("settle.membrane_unbalanced_ratio", "-", open_closed(0, 1e3), "release stage: also wait until the mean net force on the free membrane nodes is below this fraction of their mean Eq. 27 force",
      [](TriaxialCase& c) { return &c.settle.membrane_unbalanced_ratio; });
  add("settle.rigid_stage", "", {}, "rigid wall: install and release stages at the shearing friction, ended by the same criteria, before shearing (false: shear at once)",
      [](TriaxialCase& c) { return &c.settle.rigid_stage; });
  // [output]
  add("output.strain_interval", "-", open_closed(0, 0.5), "axial strain between history rows while shearing",
      [](TriaxialCase& c) { return &c.output.strain_interval; });
  add("output.snapshot_strains", "-", closed(0, 0.5), "axial strains with a snapshot (particles, contacts, membrane, force PDF, profile)",
      [](TriaxialCase& c) { return &c.output.snapshot_strains; });
  add("output.pdf_bins", "-", closed(1, 10000), "bins of the normal-force PDF (Fig. 10)", [](TriaxialCase& c) { return &c.output.pdf_bins; });
  add("output.pdf_max_ratio", "-", open_closed(0, 1000), "upper end of the PDF bins, in f_n / <f_n>",
      [](TriaxialCase& c) { return &c.output.pdf_max_ratio; });
  add("output.profile_bins", "-", closed(1, 10000), "height bins of the membrane radial profile", [](TriaxialCase& c) { return &c.output.profile_bins; });
  add("output.checkpoint_interval", "s", closed(0, 1e9), "wall-clock seconds between checkpoints; 0 = only at stage ends and on SIGINT/SIGTERM",
      [](TriaxialCase& c) { return &c.output.checkpoint_interval; });
  add("output.progress_interval", "s", closed(0, 1e9), "wall-clock seconds between progress lines; 0 = silent",
      [](TriaxialCase& c) { return &c.output.progress_interval; });
  return t;
}

const Parameter* find_parameter(const std::string& key) {
  for (const Parameter& p : triaxial_parameters())
    if (p.key == key) return &p;
  return nullptr;
}

std::string value_text(ValueRef ref) {
  return std::visit(
      [](auto* v) -> std::string {
        using T = std::remove_pointer_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) return number(*v);
        else if constexpr (std::is_same_v<T, std::int64_t>) return std::to_string(*v);
        else if constexpr (std::is_same_v<T, bool>) return *v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) {
          std::string q = "\"";
          for (char ch : *v) q += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
          return q + "\"";
        } else {
          std::string s = "[";
          for (std::size_t i = 0; i < v->size(); ++i) s += (i ? ", " : "") + number((*v)[i]);
          return s + "]";
        }
      },
      ref);
}

[[noreturn]] void fail(const TriaxialCase& c, const std::string& key, const std::string& message) {
  throw Error(where(c, key) + message);
}

void check_range(const TriaxialCase& c, const Parameter& p, double v, const std::string& shown) {
  if (!p.range.contains(v)) {
    fail(c, p.key, p.key + " = " + shown + (p.unit.empty() || p.unit == "-" ? "" : " " + p.unit) + " is outside " +
                       p.range.text() + ": " + p.doc);
  }
}

// Assigns one TOML value to its parameter, checking type and range.
void assign(TriaxialCase& c, const Parameter& p, const toml::node& node) {
  const ValueRef ref = p.ref(c);
  auto type_error = [&](const char* expected) {
    fail(c, p.key, p.key + " must be " + expected + " (" + p.doc + ")");
  };
  if (auto* d = std::get_if<double*>(&ref)) {
    if (!node.is_number()) type_error("a number");
    **d = node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get();
  } else if (auto* i = std::get_if<std::int64_t*>(&ref)) {
    if (!node.is_integer()) type_error("an integer");
    **i = node.as_integer()->get();
  } else if (auto* b = std::get_if<bool*>(&ref)) {
    if (!node.is_boolean()) type_error("true or false");
    **b = node.as_boolean()->get();
  } else if (auto* s = std::get_if<std::string*>(&ref)) {
    if (!node.is_string()) type_error("a string");
    **s = node.as_string()->get();
  } else if (auto* list = std::get_if<std::vector<double>*>(&ref)) {
    const toml::array* array = node.as_array();
    if (!array) type_error("an array of numbers");
    (*list)->clear();
    for (const toml::node& e : *array) {
      if (!e.is_number()) type_error("an array of numbers");
      (*list)->push_back(e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get());
    }
  }
}

std::string known_keys(const std::string& section) {
  std::string out;
  for (const Parameter& p : triaxial_parameters())
    if (p.key.compare(0, section.size() + 1, section + ".") == 0) out += (out.empty() ? "" : ", ") + p.key.substr(section.size() + 1);
  return out;
}

std::string known_sections() {
  std::set<std::string> s;
  for (const Parameter& p : triaxial_parameters()) s.insert(p.key.substr(0, p.key.find('.')));
  std::string out;
  for (const auto& name : s) out += (out.empty() ? "" : ", ") + ("[" + name + "]");
  return out;
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  return (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
}

std::string Range::text() const {
  return (low_open ? "(" : "[") + number(low) + ", " + number(high) + (high_open ? ")" : "]");
}

const std::vector<Parameter>& triaxial_parameters() {
  static const std::vector<Parameter> table = make_table();  // immutable after construction
  return table;
}

TriaxialCase default_triaxial_case() {
  TriaxialCase c;  // the keys cases/T1.toml sets away from their defaults (Table 1, docs/paper_errata.md)
  c.run.name = "T1-ball";
  c.specimen.diameter = 0.0708;
  c.specimen.height = 0.1381;
  c.specimen.porosity = 0.40;
  c.specimen.preparation = "loose";
  c.membrane.ratio = 35.0;
  c.membrane.extension = 0.01;
  return c;
}

double resolved_timestep_fraction(const RunParameters& run) {
  if (run.timestep_fraction > 0.0) return run.timestep_fraction;
  return run.dashpots == "half_step" ? half_step_timestep_fraction : implicit_timestep_fraction;
}

std::string where(const TriaxialCase& c, const std::string& key) {
  if (const auto set = c.overrides.find(key); set != c.overrides.end()) return "--set " + key + "=" + set->second + ": ";
  const auto it = c.lines.find(key);
  if (c.source.empty()) return "";
  if (it == c.lines.end()) return c.source + ": ";
  return it->second.file + ":" + std::to_string(it->second.line) + ": ";
}

double mean_particle_volume(const SpecimenParameters& s) {
  const double a = s.radius_min, b = s.radius_max;
  const double r3 = b > a ? (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a)) : a * a * a;  // E[r^3], r uniform
  return 4.0 / 3.0 * M_PI * r3;
}

std::int64_t resolved_particle_count(const SpecimenParameters& s) {
  if (s.particle_count > 0) return s.particle_count;
  const double volume = M_PI * 0.25 * s.diameter * s.diameter * s.height;
  return static_cast<std::int64_t>(std::llround((1.0 - s.porosity) * volume / mean_particle_volume(s)));
}

double generation_porosity(const SpecimenParameters& s) {
  const double volume = M_PI * 0.25 * s.diameter * s.diameter * s.height;
  return 1.0 - static_cast<double>(resolved_particle_count(s)) * mean_particle_volume(s) / volume;
}

double membrane_ball_radius(const TriaxialCase& c) {
  if (c.membrane.ball_radius > 0.0) return c.membrane.ball_radius;
  // R = R_wall + gap r and r = R / ratio  =>  r = R_wall / (ratio - gap).
  return 0.5 * c.specimen.diameter / (c.membrane.ratio - c.membrane.gap);
}

bool uses_area_term(const TriaxialCase& c) {
  const dem::AreaTermMode mode = dem::parse_area_term_mode(c.membrane.area_term, "membrane.area_term");
  return dem::resolve_area_term(mode, c.membrane.poisson, true, "membrane.area_term");
}

// A loose specimen forms at the grains' own friction; a dense one is packed at a lower friction.
double preparation_friction(const SpecimenParameters& s) {
  return s.preparation == "loose" ? s.friction : s.consolidation_friction;
}

double preparation_platen_friction(const WallParameters& w) {
  return w.preparation_platen_friction == -1.0 ? w.platen_friction : w.preparation_platen_friction;
}

double membrane_radius(const TriaxialCase& c) {
  return 0.5 * c.specimen.diameter + c.membrane.gap * membrane_ball_radius(c);
}

namespace {

void validate_run(const TriaxialCase& c) {
  TriaxialCase scratch = c;  // the table hands out mutable references
  for (const Parameter& p : triaxial_parameters()) {
    const ValueRef ref = p.ref(scratch);
    if (auto* d = std::get_if<double*>(&ref)) {
      check_range(c, p, **d, number(**d));
    } else if (auto* i = std::get_if<std::int64_t*>(&ref)) {
      check_range(c, p, static_cast<double>(**i), std::to_string(**i));
    } else if (auto* s = std::get_if<std::string*>(&ref)) {
      if (!p.choices.empty() && std::find(p.choices.begin(), p.choices.end(), **s) == p.choices.end()) {
        std::string allowed;
        for (const auto& ch : p.choices) allowed += (allowed.empty() ? "" : ", ") + ("\"" + ch + "\"");
        fail(c, p.key, p.key + " = \"" + **s + "\" is not allowed; use one of " + allowed + " (" + p.doc + ")");
      }
    } else if (auto* list = std::get_if<std::vector<double>*>(&ref)) {
      for (double v : **list) check_range(c, p, v, number(v) + " (in " + value_text(ref) + ")");
    }
  }

  const SpecimenParameters& s = c.specimen;
  if (c.walls.preparation_platen_friction < 0.0 && c.walls.preparation_platen_friction != -1.0) {
    fail(c, "walls.preparation_platen_friction",
         "walls.preparation_platen_friction = " + number(c.walls.preparation_platen_friction) +
             " is neither a friction coefficient in [0, 10] nor -1 (= walls.platen_friction)");
  }
  if (s.radius_min > s.radius_max) {
    fail(c, "specimen.radius_min", "specimen.radius_min = " + number(s.radius_min) + " m exceeds specimen.radius_max = " +
                                       number(s.radius_max) + " m");
  }
  if (s.height < 4.0 * s.radius_max) {
    fail(c, "specimen.height", "specimen.height = " + number(s.height) + " m leaves less than two particle layers (4 radius_max = " +
                                   number(4.0 * s.radius_max) + " m): the platens would overlap the particles");
  }
  if (s.diameter < 4.0 * s.radius_max) {
    fail(c, "specimen.diameter", "specimen.diameter = " + number(s.diameter) + " m is less than 4 radius_max = " +
                                     number(4.0 * s.radius_max) + " m");
  }
  const double porosity = generation_porosity(s);
  const std::int64_t count = resolved_particle_count(s);
  if (count < 10) {
    fail(c, s.particle_count > 0 ? "specimen.particle_count" : "specimen.porosity",
         "the specimen would hold " + std::to_string(count) + " particles; at least 10 are needed");
  }
  if (porosity < 0.3) {
    fail(c, "specimen.particle_count", "specimen.particle_count = " + std::to_string(count) + " gives a generation porosity of " +
                                           number(porosity) + " in the " + number(s.diameter) + " m x " + number(s.height) +
                                           " m cylinder; spheres cannot be generated below 0.3");
  }
  if (c.test.boundary != "ball" && c.membrane.area_term == "on") {
    fail(c, "membrane.area_term", "membrane.area_term = \"on\" with test.boundary = \"" + c.test.boundary +
                                      "\": only the ball membrane takes an area term; use \"auto\" or \"off\"");
  }
  const double integral = c.walls.cylinder_servo_integral_steps, shortest = dem::shortest_integral_steps(c.consolidation.servo_relaxation);
  if (integral != 0.0 && integral < shortest) {
    fail(c, "walls.cylinder_servo_integral_steps",
         "walls.cylinder_servo_integral_steps = " + number(integral) + " steps is below 4 / consolidation.servo_relaxation = " +
             number(shortest) + " steps, where the servo would overshoot and ring; use 0 (proportional only) or at least that");
  }
  if (c.membrane.bending && c.test.boundary != "fem") {
    fail(c, "membrane.bending", "membrane.bending = true with test.boundary = \"" + c.test.boundary +
                                    "\": only the FEM membrane has plate bending; set test.boundary = \"fem\" or membrane.bending = false");
  }
  if (c.test.boundary == "ball") {
    bool area_term = false;
    try {
      area_term = uses_area_term(c);
    } catch (const Error& e) {
      fail(c, "membrane.area_term", e.what());
    }
    try {
      dem::validate_ball_membrane(c.membrane.young_modulus, c.membrane.poisson, c.membrane.thickness, area_term);
    } catch (const Error& e) {
      fail(c, "membrane.poisson", std::string(e.what()) + " (membrane.poisson, membrane.young_modulus, membrane.thickness)");
    }
    const double r = membrane_ball_radius(c);
    if (r >= s.radius_min) {
      fail(c, c.membrane.ball_radius > 0 ? "membrane.ball_radius" : "membrane.ratio",
           "membrane ball radius " + number(r) + " m is not smaller than specimen.radius_min = " + number(s.radius_min) +
               " m: specimen particles would not fit the membrane's curvature (§3.1 suggests about 1/3)");
    }
  }
  if (c.test.boundary != "rigid") {
    const double r = membrane_ball_radius(c);
    if (std::round(M_PI * membrane_radius(c) / r) < 6.0) {
      fail(c, "membrane.ratio", "membrane ball radius " + number(r) + " m leaves fewer than 6 " +
                                    (c.test.boundary == "ball" ? "balls" : "nodes") + " per ring");
    }
  }
  if (c.output.strain_interval >= c.test.final_axial_strain) {
    fail(c, "output.strain_interval", "output.strain_interval = " + number(c.output.strain_interval) +
                                          " must be smaller than test.final_axial_strain = " + number(c.test.final_axial_strain));
  }
  for (double e : c.output.snapshot_strains) {
    if (e > c.test.final_axial_strain + 1e-12) {
      fail(c, "output.snapshot_strains", "output.snapshot_strains holds " + number(e) + ", beyond test.final_axial_strain = " +
                                             number(c.test.final_axial_strain));
    }
  }
  if (c.settle.min_steps > c.settle.max_steps) {
    fail(c, "settle.min_steps", "settle.min_steps = " + std::to_string(c.settle.min_steps) + " exceeds settle.max_steps = " +
                                    std::to_string(c.settle.max_steps));
  }
}

}  // namespace

TriaxialCase boundary_case(const TriaxialCase& c, const std::string& boundary) {
  TriaxialCase b = c;
  b.test.boundary = boundary;
  b.membrane.bending = c.membrane.bending && boundary == "fem";  // plate bending is the FEM membrane's alone
  if (boundary != "ball") b.membrane.self_contact = MembraneParameters{}.self_contact;  // the ball membrane's alone
  return b;
}

void validate(const TriaxialCase& c, const std::vector<std::string>& compared) {
  if (compared.empty()) {
    validate_run(c);
    return;
  }
  validate_run(boundary_case(c, c.test.boundary));  // the consolidation
  for (const std::string& b : compared) {
    try {
      validate_run(boundary_case(c, b));
    } catch (const Error& e) {
      throw Error("the comparison's " + b + " boundary: " + e.what());
    }
  }
}

CaseOverride parse_case_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--set " + text + ": expected key=value, for example --set membrane.thickness=0.6e-3");
  auto trim = [](std::string s) {
    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  };
  return {trim(text.substr(0, eq)), trim(text.substr(eq + 1))};
}

std::vector<CaseOverride> parse_case_overrides(const std::vector<std::string>& texts) {
  std::vector<CaseOverride> out;
  for (const std::string& t : texts) out.push_back(parse_case_override(t));
  return out;
}

namespace {

// Puts each override into the parsed file's table, so that it goes through the same type,
// range and consistency checks as a key written in the file.
void apply_overrides(toml::table& root, const std::vector<CaseOverride>& overrides, TriaxialCase& c) {
  for (const CaseOverride& o : overrides) {
    const std::string shown = "--set " + o.key + "=" + o.value + ": ";
    const Parameter* p = find_parameter(o.key);
    if (!p) {
      const std::string section = o.key.substr(0, o.key.find('.'));
      const std::string known = known_keys(section);
      throw Error(shown + "unknown key '" + o.key + "'; " +
                  (known.empty() ? "known sections: " + known_sections() : "known keys in [" + section + "]: " + known));
    }
    if (o.value.empty()) throw Error(shown + "no value given for " + o.key + " (" + p->doc + ")");
    toml::table parsed;
    try {
      const std::string text = "value = " + o.value, source = "--set";
      parsed = toml::parse(text, source);
    } catch (const toml::parse_error&) {
    }
    toml::node* node = parsed.get("value");
    const bool wants_string = std::holds_alternative<std::string*>(p->ref(c));
    const std::string section = p->key.substr(0, p->key.find('.')), name = p->key.substr(section.size() + 1);
    toml::table* table = root[section].as_table();
    if (!table) table = root.insert_or_assign(section, toml::table{}).first->second.as_table();
    if (node && (!wants_string || node->is_string())) {
      table->insert_or_assign(name, *node);
    } else if (wants_string) {
      table->insert_or_assign(name, o.value);  // a bare word: the string itself
    } else {
      throw Error(shown + "'" + o.value + "' is not a TOML value; " + p->key + " takes " +
                  (std::holds_alternative<std::vector<double>*>(p->ref(c)) ? "an array of numbers like [0, 0.01]"
                   : std::holds_alternative<bool*>(p->ref(c))              ? "true or false"
                                                                            : "a number") +
                  (p->unit.empty() || p->unit == "-" ? "" : " in " + p->unit) + " (" + p->doc + ")");
    }
    c.overrides[p->key] = o.value;
  }
}

}  // namespace

namespace {

std::string read_text(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + what + " '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

toml::table parse_toml(const std::string& text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw Error(source_name + ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) +
                ": TOML syntax error: " + std::string(e.description()));
  }
}

// The file's tables with its base files' keys underneath: `base` is read (recursively) and the
// file's keys replace the base's key by key. Each node keeps the file and line it came from.
toml::table with_base_files(toml::table root, const std::string& source_name, std::vector<std::string>& chain) {
  toml::node* base = root.get("base");
  if (!base) return root;
  const int line = static_cast<int>(base->source().begin.line);
  const std::optional<std::string> name = base->value<std::string>();
  if (!name || name->empty())
    throw Error(source_name + ":" + std::to_string(line) + ": base must be the name of a case file, e.g. base = \"T1.toml\"");
  if (source_name.empty()) throw Error("base = \"" + *name + "\": a case given as text has no folder to find its base file in");
  auto canonical = [](const std::filesystem::path& f) {
    std::error_code ec;
    const std::filesystem::path c = std::filesystem::weakly_canonical(f, ec);
    return (ec ? f : c).string();
  };
  if (chain.empty()) chain.push_back(canonical(source_name));
  const std::filesystem::path path = std::filesystem::path(source_name).parent_path() / *name;
  const std::string key = canonical(path);
  if (std::find(chain.begin(), chain.end(), key) != chain.end())
    throw Error(source_name + ":" + std::to_string(line) + ": base = \"" + *name + "\" makes a cycle of base files (" + path.string() +
                " is already being read)");
  if (!std::filesystem::is_regular_file(path))
    throw Error(source_name + ":" + std::to_string(line) + ": base file '" + path.string() + "' does not exist");
  chain.push_back(key);
  toml::table merged = with_base_files(parse_toml(read_text(path, "base file"), path.string()), path.string(), chain);
  chain.pop_back();
  root.erase("base");
  for (auto& [section_key, section] : root) {
    toml::table* own = section.as_table();
    toml::table* under = merged[section_key].as_table();
    if (!own || !under) {
      merged.insert_or_assign(section_key, std::move(section));
      continue;
    }
    for (auto& [key_name, node] : *own) under->insert_or_assign(key_name, std::move(node));
  }
  return merged;
}

}  // namespace

namespace {

// The case as read and overridden, not yet validated.
// `start` is what the keys the text leaves out take: their defaults, or the built-in case.
TriaxialCase parse_unchecked(const std::string& toml_text, const std::string& source_name,
                             const std::vector<CaseOverride>& overrides, TriaxialCase start = {}) {
  std::vector<std::string> chain;
  toml::table root = with_base_files(parse_toml(toml_text, source_name), source_name, chain);
  TriaxialCase c = std::move(start);
  c.source = source_name;
  apply_overrides(root, overrides, c);
  auto line_of = [](const toml::node& n) { return static_cast<int>(n.source().begin.line); };
  // The file (this one or a base file) a node was read from.
  auto file_of = [&](const toml::node& n) { return n.source().path ? *n.source().path : source_name; };
  for (const auto& [section_key, section] : root) {
    const std::string section_name(section_key.str());
    const toml::table* table = section.as_table();
    if (!table) {
      throw Error(file_of(section) + ":" + std::to_string(line_of(section)) + ": unknown key '" + section_name +
                  "' at the top level; the case file has the sections " + known_sections() + " and may start with base = \"FILE\"");
    }
    if (known_keys(section_name).empty()) {
      throw Error(file_of(section) + ":" + std::to_string(line_of(section)) + ": unknown section [" + section_name +
                  "]; known sections: " + known_sections());
    }
    for (const auto& [key, node] : *table) {
      const std::string full = section_name + "." + std::string(key.str());
      const Parameter* p = find_parameter(full);
      if (!p) {
        throw Error(file_of(node) + ":" + std::to_string(line_of(node)) + ": unknown key '" + full + "'; known keys in [" +
                    section_name + "]: " + known_keys(section_name));
      }
      c.lines[full] = {file_of(node), line_of(node)};
      assign(c, *p, node);
    }
  }
  return c;
}

}  // namespace

TriaxialCase parse_triaxial_case(const std::string& toml_text, const std::string& source_name,
                                 const std::vector<CaseOverride>& overrides, const std::vector<std::string>& compared) {
  TriaxialCase c = parse_unchecked(toml_text, source_name, overrides);
  validate(c, compared);
  return c;
}

TriaxialCase read_triaxial_case(const std::filesystem::path& path, const std::vector<CaseOverride>& overrides) {
  return parse_triaxial_case(read_text(path, "case file"), path.string(), overrides);
}

TriaxialCase load_triaxial_case(const std::filesystem::path& path, const std::vector<CaseOverride>& overrides, bool quick,
                               const std::vector<std::string>& compared) {
  TriaxialCase c = path.empty() ? parse_unchecked("", "", overrides, default_triaxial_case())
                                : parse_unchecked(read_text(path, "case file"), path.string(), overrides);
  // --quick derives the history interval and the snapshots from the final strain: check them as it sets them.
  if (quick) c = quick_variant(c);
  validate(c, compared);
  return c;
}

bool extends_case(const TriaxialCase& stored, const TriaxialCase& wanted) {
  const double reached = stored.test.final_axial_strain;
  if (!(wanted.test.final_axial_strain > reached)) return false;
  auto up_to_reached = [reached](std::vector<double> strains) {  // the snapshots the stored run has taken
    std::sort(strains.begin(), strains.end());
    strains.erase(std::upper_bound(strains.begin(), strains.end(), reached), strains.end());
    return strains;
  };
  if (up_to_reached(stored.output.snapshot_strains) != up_to_reached(wanted.output.snapshot_strains)) return false;
  TriaxialCase a = run_identity(stored), b = run_identity(wanted);
  a.test.final_axial_strain = b.test.final_axial_strain;
  a.output.snapshot_strains = b.output.snapshot_strains;
  return to_toml(a) == to_toml(b);
}

TriaxialCase run_identity(TriaxialCase c) {
  c.run.threads = 0;
  c.run.timestep_fraction = resolved_timestep_fraction(c.run);
  return c;
}

std::string to_toml(const TriaxialCase& c) {
  TriaxialCase scratch = c;
  std::ostringstream out;
  out << "# flexmem triaxial case (every key; units and ranges in cases/README.md)\n";
  std::string section;
  for (const Parameter& p : triaxial_parameters()) {
    const std::string s = p.key.substr(0, p.key.find('.'));
    if (s != section) {
      out << (section.empty() ? "" : "\n") << "[" << s << "]\n";
      section = s;
    }
    std::string line = p.key.substr(s.size() + 1) + " = " + value_text(p.ref(scratch));
    out << line << std::string(line.size() < 40 ? 40 - line.size() : 1, ' ') << "# " << (p.unit.empty() ? "" : p.unit + ", ")
        << p.doc << "\n";
  }
  return out.str();
}

std::string with_keys_of_older_builds(const std::string& stored_toml) {
  const toml::table root = parse_toml(stored_toml, "stored case");
  const toml::table* membrane = root["membrane"].as_table();
  if (!membrane || membrane->contains("self_contact") || root["test"]["boundary"].value_or(std::string()) != "ball") return stored_toml;
  const std::string header = "[membrane]\n";
  const auto at = stored_toml.find(header);
  if (at == std::string::npos) return stored_toml;
  return stored_toml.substr(0, at + header.size()) + "self_contact = \"bond\"                   # written by a build before this key: its ball membrane had the bonds' self-contact\n" +
         stored_toml.substr(at + header.size());
}

TriaxialCase quick_variant(const TriaxialCase& c) {
  TriaxialCase q = c;
  const std::int64_t count = resolved_particle_count(c.specimen);
  const double target = 150.0;
  const double r_membrane = membrane_ball_radius(c);
  if (count > target) {
    // Same porosity, radii and aspect ratio: scale both lengths by the cube root of the count ratio.
    const double f = std::cbrt(target / static_cast<double>(count));
    q.specimen.diameter *= f;
    q.specimen.height *= f;
    q.specimen.particle_count = c.specimen.particle_count > 0 ? static_cast<std::int64_t>(target) : 0;
    q.membrane.extension *= f;
  }
  q.membrane.ball_radius = r_membrane;  // keep the membrane ball size (and so its time step)
  q.test.final_axial_strain = std::min(c.test.final_axial_strain, 0.03);
  q.output.strain_interval = q.test.final_axial_strain / 15.0;
  q.output.snapshot_strains = {0.0, q.test.final_axial_strain};
  q.run.name = c.run.name + "-quick";
  return q;
}

}  // namespace flexmem::triaxial
