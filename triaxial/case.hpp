#pragma once
// The triaxial case file (TOML): typed parameter structs, one table of every key with its
// default, allowed range, unit and doc line, parsing with errors that name the key, the
// value, the range and file:line, and the built-in default case.
//
// Sections: [run] numerics, [test] what is tested, [specimen] particles, [walls] rigid
// platens and cylinder, [consolidation] servo stage, [membrane] bonded-ball membrane,
// [settle] equilibrium stages, [output] measurements and files. cases/README.md lists every key.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace flexmem::triaxial {

struct RunParameters {
  std::string name = "default-T1-ball";
  std::int64_t seed = 1;
  double timestep_fraction = 0.0;   // of the critical time step; 0 = the default of `dashpots` (resolved_timestep_fraction)
  double timestep = 0.0;            // s, 0 = automatic
  std::int64_t threads = 0;         // 0 = automatic (triaxial/thread_count.hpp)
  std::string dashpots = "implicit";  // "implicit" or "half_step" (DemConfig::implicit_dashpots)
};

// The fraction of the critical time step a run steps at: run.timestep_fraction, or where that is 0
// the default of its dashpots, each onset of docs/time_step.md over the margin 1.25: implicit
// 0.841 / 1.25 -> 0.65, at the half step 0.314 / 1.25 -> 0.25.
inline constexpr double implicit_timestep_fraction = 0.65;
inline constexpr double half_step_timestep_fraction = 0.25;
double resolved_timestep_fraction(const RunParameters& run);

struct TestParameters {
  std::string boundary = "ball";        // one of lateral_boundary_names() (lateral_boundary.hpp)
  double confining_stress = 50e3;       // Pa, sigma_3 (Table 1, T1)
  double platen_speed = 0.05;           // m/s, each platen (§6.1)
  double final_axial_strain = 0.16;     // -, Eq. 30 (§6.1)
};

struct SpecimenParameters {
  double diameter = 0.044;              // m, rigid generation cylinder
  double height = 0.088;                // m
  std::int64_t particle_count = 0;      // 0 = from porosity
  double porosity = 0.42;               // -, of the generated packing in the cylinder
  double radius_min = 3.0e-3;           // m (Table 2: ~3.5 mm mean, docs/paper_errata.md)
  double radius_max = 4.0e-3;           // m
  double density = 920.0;               // kg/m^3 (Table 2)
  double normal_stiffness = 2e6;        // N/m (Table 2)
  double shear_stiffness = 1e6;         // N/m (Table 2)
  double friction = 0.26;               // - (Table 2)
  double consolidation_friction = 0.1;  // -, during generation and consolidation of a dense specimen
  std::string preparation = "dense";    // "dense": at consolidation_friction; "loose": at friction (§6.3)
  double damping_ratio = 0.5;           // - (Table 2)
  double local_damping = 0.0;           // -, Cundall alpha
};

struct WallParameters {
  double normal_stiffness = 2e6;        // N/m
  double shear_stiffness = 1e6;         // N/m
  double platen_friction = 0.26;        // -
  double preparation_platen_friction = -1.0;  // -, in generation and consolidation; -1 = platen_friction
  double cylinder_friction = 0.0;       // -
  double damping_ratio = 0.0;           // -, a wall dashpot makes the servo chase its own velocity
  double cylinder_servo_integral_steps = 100.0;  // steps, the rigid cylinder's servo in shear (7.5 x the 4 / 0.3 bound; under 1e-3 of a shear stage's steps); 0 = off
};

struct ConsolidationParameters {
  double stress_tolerance = 0.02;       // -, relative, every wall
  double unbalanced_force_ratio = 0.02; // -
  double servo_relaxation = 0.3;        // -
  double servo_max_velocity = 0.1;      // m/s
  std::int64_t max_steps = 400000;
  std::int64_t check_interval = 200;    // steps
  std::int64_t growth_steps = 20000;    // steps of radius expansion after placement
};

struct MembraneParameters {
  double young_modulus = 1.25e6;        // Pa (§6.1)
  double poisson = 0.2;                 // - (§6.1)
  double thickness = 0.3e-3;            // m (§6.1; M1)
  double ratio = 20.0;                  // -, R/r
  double ball_radius = 0.0;             // m, 0 = R / ratio
  double gap = 0.925;                   // -, R = R_wall + gap r (§5.1)
  double extension = 0.008;             // m, beyond each platen
  double density = 2000.0;              // kg/m^3 (Table 2)
  bool auto_density = true;             // scale the membrane mass so it does not limit dt (§3.3.2)
  double damping_ratio = 0.0;           // -, bonds (Table 2)
  double local_damping = 0.3;           // -, membrane balls (undamped, the membrane rings)
  double contact_normal_stiffness = 2e6;  // N/m, membrane-specimen
  double contact_shear_stiffness = 1e6;   // N/m
  double contact_friction = 0.0;          // - (Table 2, membrane)
  double contact_damping_ratio = 0.5;     // -
  std::string self_contact = "particle";  // non-bonded ball pairs: as the membrane-particle contacts, or as soft as the "bond"s
  std::int64_t pressure_interval = 10;    // steps between Eq. 27 updates (follower load)
  std::string area_term = "auto";         // auto | on | off (ball membrane, dem/area_term.hpp)
  std::string pressure_surface = "contact";  // Eq. 27 on the contact surface or on the "nodes"
  std::string placement = "handover";     // touching, taking over from the cylinder; or "gap" (R_wall + gap r, fixed)
  std::string fem_law = "svk";            // FEM membrane: large-strain law, svk | biot (fem/membrane_law.hpp)
  bool bending = false;                   // FEM membrane: DKT plate bending with nodal rotations (fem/corotated_dkt)
};

struct SettleParameters {
  double unbalanced_force_ratio = 0.02; // -
  double stress_tolerance = 0.05;       // -, release: platen stresses vs sigma_3
  std::int64_t min_steps = 2000;
  std::int64_t max_steps = 40000;
  // Release (and the rigid wall's equivalent stage) ends on convergence: these as well.
  double sigma3_tolerance = 0.02;       // -, measured sigma_3 vs applied
  double volume_rate = 0.02;            // -, |d eps_v / dt| over the shearing rate 2 v / H
  std::int64_t rate_steps = 2000;       // steps over which the volume rate is measured
  double membrane_unbalanced_ratio = 0.05;  // -, free membrane nodes: mean net force / mean Eq. 27 force
  bool rigid_stage = true;              // the rigid wall goes through install and release too
};

struct OutputParameters {
  double strain_interval = 0.002;       // -, history rows during shearing
  std::vector<double> snapshot_strains = {0.0, 0.04, 0.08, 0.12, 0.16};
  std::int64_t pdf_bins = 30;
  double pdf_max_ratio = 6.0;           // -, f_n / <f_n>
  std::int64_t profile_bins = 20;
  double checkpoint_interval = 120.0;   // s wall-clock, 0 = only at the end of stages and on signals
  double progress_interval = 5.0;       // s wall-clock, 0 = silent
};

// A place in a case file: the file (the case file or one of its base files) and the line.
struct SourceLine {
  std::string file;
  int line = 0;
};

struct TriaxialCase {
  RunParameters run;
  TestParameters test;
  SpecimenParameters specimen;
  WallParameters walls;
  ConsolidationParameters consolidation;
  MembraneParameters membrane;
  SettleParameters settle;
  OutputParameters output;

  // Where the values came from, for messages: file path ("" = built-in), key -> the file (this
  // one or a base file) and line that set it, and the keys given as overrides (key -> the value
  // text as given).
  std::string source;
  std::map<std::string, SourceLine> lines;
  std::map<std::string, std::string> overrides;
};

// One `--set key=value`: the key as in the file ("membrane.thickness"), the value as TOML
// ("0.6e-3", "[0, 0.01]", "true"); a string may be written without quotes ("fem").
struct CaseOverride {
  std::string key, value;
};
// Splits "key=value"; throws flexmem::Error naming the text if there is no '=' or no key.
CaseOverride parse_case_override(const std::string& text);
std::vector<CaseOverride> parse_case_overrides(const std::vector<std::string>& texts);

// One documented key of the case file.
using ValueRef = std::variant<double*, std::int64_t*, std::string*, bool*, std::vector<double>*>;
struct Range {
  double low = -1e300, high = 1e300;
  bool low_open = false, high_open = false;
  bool contains(double v) const;
  std::string text() const;  // "(0, 1]"
};
struct Parameter {
  std::string key;                   // "section.name"
  std::string unit;                  // "Pa", "m", "-", "steps", "s"
  std::string doc;                   // one line
  Range range;                       // numbers (and every element of a list)
  std::vector<std::string> choices;  // strings
  std::function<ValueRef(TriaxialCase&)> ref;
};

// Every key, in file order.
const std::vector<Parameter>& triaxial_parameters();

// A default-constructed TriaxialCase holds every key's default: what a case file gets for a key it
// leaves out (the specimen keys those of the former small built-in case, so older files keep their
// specimens). The built-in case of `flexmem triaxial` with no case file is another: the paper-size
// T1 with the ball membrane, the same run as cases/T1-ball.toml (a test keeps them equal).
TriaxialCase default_triaxial_case();

// Reads a case file over the defaults, applies the overrides to its keys (as if edited in the
// file) and validates it. A file may start with `base = "OTHER.toml"` (relative to the file's
// folder): the base file's keys are read first and the file's own keys replace them, key by key;
// a base may have a base (a cycle is an error). Throws flexmem::Error naming the file, line (or the --set), key, value
// and allowed range for syntax errors, unknown keys, wrong types and values out of range or
// inconsistent. `compared` (see validate) validates it as the template of a comparison.
TriaxialCase read_triaxial_case(const std::filesystem::path& path, const std::vector<CaseOverride>& overrides = {});
TriaxialCase parse_triaxial_case(const std::string& toml_text, const std::string& source_name,
                                 const std::vector<CaseOverride>& overrides = {}, const std::vector<std::string>& compared = {});

// The command line's case: the file (the built-in default when path is empty) with the overrides,
// made into the --quick variant if asked, then validated (so `--quick --set
// test.final_axial_strain=0.002` is checked with the history interval --quick derives from it).
TriaxialCase load_triaxial_case(const std::filesystem::path& path, const std::vector<CaseOverride>& overrides, bool quick,
                               const std::vector<std::string>& compared = {});

// Range and consistency checks (also for cases built in code); throws flexmem::Error. With
// `compared` empty, as one run of its test.boundary; otherwise as the template of a comparison of
// those lateral boundaries: its consolidation and each boundary's own case (boundary_case).
void validate(const TriaxialCase& c, const std::vector<std::string>& compared = {});

// The case one boundary of a comparison runs: test.boundary set, and the keys of another boundary's
// model at their neutral value (membrane.bending only for the FEM membrane); boundary "" sets every
// such key to its neutral value (what the consolidation, before any boundary, is compared on).
TriaxialCase boundary_case(const TriaxialCase& c, const std::string& boundary);

// The case as TOML, every key with its value, unit and doc line: reading it back gives the same case.
std::string to_toml(const TriaxialCase& c);

// A resolved case (to_toml) that an older build stored with its run: a key added since that changes
// the physics gets the value that build ran with, not the new default, so that an older run is
// never reused as a run of the new model. Today: membrane.self_contact = "bond" for a ball run.
std::string with_keys_of_older_builds(const std::string& stored_toml);

// The keys that make two cases the same run: run.threads left out (it changes no result) and
// run.timestep_fraction resolved (0 and the dashpots' default fraction step alike).
TriaxialCase run_identity(TriaxialCase c);

// Whether `wanted` is `stored` sheared further: the same case but for a larger test.final_axial_strain,
// with the same output.snapshot_strains up to the stored final strain (more may follow), compared on
// their run_identity.
bool extends_case(const TriaxialCase& stored, const TriaxialCase& wanted);

// The --quick variant: same materials, a specimen of ~150 particles (geometry scaled, radii
// kept), membrane ball radius kept, sheared to at most 3 % axial strain. See cases/README.md.
TriaxialCase quick_variant(const TriaxialCase& c);

// Derived numbers shared by the driver and the checks.
double mean_particle_volume(const SpecimenParameters& s);  // m^3, radius uniform in [min, max]
std::int64_t resolved_particle_count(const SpecimenParameters& s);
double generation_porosity(const SpecimenParameters& s);   // with the resolved count
double membrane_ball_radius(const TriaxialCase& c);       // m, requested r (mesh rounding aside)
double membrane_radius(const TriaxialCase& c);            // m, R = R_wall + gap r
// Whether the ball membrane gets the area term (membrane.area_term resolved for its regular hex
// lattice); throws flexmem::Error for "off" with nu > 1/3 or a value other than auto/on/off.
bool uses_area_term(const TriaxialCase& c);
double preparation_friction(const SpecimenParameters& s); // -, friction of generation and consolidation
double preparation_platen_friction(const WallParameters& w);  // -, platen friction of generation and consolidation

// "file:line: " for a key read from a file, "--set key=value: " for an override, "" otherwise (for messages).
std::string where(const TriaxialCase& c, const std::string& key);

}  // namespace flexmem::triaxial
