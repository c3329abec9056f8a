#include "coupling/triaxial.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "coupling/atomic_file.hpp"
#include "coupling/stop_signal.hpp"
#include "coupling/triaxial_checkpoint.hpp"
#include "coupling/triaxial_fem_membrane.hpp"
#include "coupling/triaxial_output.hpp"
#include "dem/fabric.hpp"
#include "dem/membrane_pressure.hpp"
#include "dem/membrane_profile.hpp"
#include "dem/membrane_stiffness.hpp"
#include "dem/specimen_generation.hpp"
#include "dem/specimen_volume.hpp"
#include "dem/system.hpp"
#include "dem/triaxial_strains.hpp"
#include "meshes/error.hpp"
#include "meshes/hex_cylinder.hpp"

namespace flexmem::coupling {

namespace {

using Clock = std::chrono::steady_clock;
using dem::Vec3;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// The engine has no per-pair "no contact" switch: membrane-platen contacts get a stiffness
// so small that their force (< 1e-10 N at cm overlaps) is nothing (issue 5: contacts off).
constexpr double off_stiffness = 1e-9;
constexpr std::int64_t update_interval = 10;  // steps between radius-expansion and platen-capture updates

std::string fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

class Run {
 public:
  Run(const TriaxialCase& c, const TriaxialOptions& o) : case_(c), options_(o) {
    validate(case_);
    ensure_writable_directory(options_.out_dir);
    std::error_code ec;
    std::filesystem::remove(options_.out_dir / checkpoint_file_name, ec);  // a fresh run replaces an old one
    record_.name = case_.run.name;
    record_.case_toml = to_toml(case_);
    start_fresh();
  }

  Run(const std::filesystem::path& dir, const TriaxialOptions& o) : options_(o) {
    options_.out_dir = dir;
    TriaxialCheckpoint cp = read_triaxial_checkpoint(dir / checkpoint_file_name);
    case_ = parse_triaxial_case(cp.record.case_toml, (dir / "checkpoint.h5:/record/case").string());
    restore(std::move(cp));
    note("resumed at step " + std::to_string(sys_->step_count()) + " (stage " + stage_name(st_.stage) + ")");
  }

  // A new run in options.out_dir that starts from a consolidated specimen with another boundary.
  Run(TriaxialCheckpoint cp, const TriaxialCase& c, const TriaxialOptions& o) : case_(c), options_(o) {
    validate(case_);
    if (cp.driver.stage != TriaxialStage::consolidated)
      throw Error(std::string("branching needs a checkpoint of a consolidated specimen; this one is in stage ") + stage_name(cp.driver.stage));
    ensure_writable_directory(options_.out_dir);
    cp.record.name = case_.run.name;
    cp.record.case_toml = to_toml(case_);
    restore(std::move(cp));
    note("continuing from the consolidated specimen with boundary = " + case_.test.boundary);
  }

  TriaxialSummary execute() {
    StopSignalGuard guard;
    csv_ = std::make_unique<HistoryCsv>(options_.out_dir / "history.csv", record_.history);
    start_time_ = last_checkpoint_ = last_progress_ = Clock::now();
    progress_step_ = origin_step_ = sys_->step_count();
    stage_builds_ = sys_->neighbour_builds();
    stage_clock_ = Clock::now();
    progress_strain_ = 0.0;
    try {
      while (st_.stage != TriaxialStage::done) {
        bool completed = false;
        switch (st_.stage) {
          case TriaxialStage::generate: completed = generate(); break;
          case TriaxialStage::consolidate: completed = consolidate(); break;
          case TriaxialStage::consolidated: completed = start_boundary(); break;
          case TriaxialStage::install:
          case TriaxialStage::release: completed = settle(); break;
          case TriaxialStage::shear: completed = shear(); break;
          case TriaxialStage::done: completed = true; break;
        }
        if (!completed) return interrupted();
        checkpoint();
        if (options_.stop_when_consolidated && st_.stage == TriaxialStage::consolidated) {
          write_triaxial_files(options_.out_dir, record_);
          return summary(false);
        }
      }
    } catch (const Error& e) {
      // Keep everything measured so far, with a last snapshot of the failed state to look at.
      try {
        const bool sheared = st_.stage == TriaxialStage::shear;
        record_.snapshots.push_back(take_snapshot(sheared ? dem::axial_strain(st_.H0, top_z() - bottom_z()) : nan));
        write_triaxial_files(options_.out_dir, record_);
      } catch (const Error&) {
      }
      throw Error(std::string(e.what()) + "\n(run stopped in stage " + stage_name(st_.stage) + " at step " +
                  std::to_string(sys_->step_count()) + "; data written so far is in " + options_.out_dir.string() + ")");
    }
    write_triaxial_files(options_.out_dir, record_);
    return summary(true);
  }

 private:
  // ------------------------------------------------------------------ set-up
  void restore(TriaxialCheckpoint cp) {
    record_ = std::move(cp.record);
    st_ = cp.driver;
    sys_ = std::make_unique<dem::DemSystem>(cp.dem);
    if (cp.fem) {
      meshes::SurfaceMesh mesh;
      mesh.nodes = cp.fem->reference;
      mesh.triangles = record_.membrane_triangles;
      fem_ = std::make_unique<TriaxialFemMembrane>(*sys_, mesh, fem_params(st_.membrane_density_scale), fem_contact_params(),
                                                   case_.specimen.radius_max);
      fem_->restore(*cp.fem);
    }
  }

  void start_fresh() {
    dem::DemConfig config;
    config.threads = static_cast<int>(case_.run.threads);
    sys_ = std::make_unique<dem::DemSystem>(config);
    const SpecimenParameters& s = case_.specimen;
    const double wall_radius = 0.5 * s.diameter;

    dem::Material grain;
    grain.density = s.density;
    grain.local_damping = s.local_damping;
    st_.mat_specimen = sys_->add_material(grain);
    st_.mat_platen = sys_->add_material(dem::Material{});
    st_.mat_cylinder = sys_->add_material(dem::Material{});
    set_specimen_friction(s.consolidation_friction);
    sys_->set_contact(st_.mat_platen, st_.mat_specimen, wall_contact(case_.walls.platen_friction));
    sys_->set_contact(st_.mat_cylinder, st_.mat_specimen, wall_contact(case_.walls.cylinder_friction));
    add_membrane_material();  // for every boundary, so one consolidated specimen serves all (flexmem compare)

    // Random sequential addition at reduced radii (solid fraction <= 0.25), then radius expansion.
    dem::SeededRandom rng(static_cast<std::uint64_t>(case_.run.seed));
    const int n = static_cast<int>(resolved_particle_count(s));
    st_.final_radius = dem::sample_radii(n, s.radius_min, s.radius_max, rng);
    const double solid = 1.0 - generation_porosity(s);
    st_.growth_scale = std::min(1.0, std::cbrt(0.25 / solid));
    std::vector<double> placed(st_.final_radius);
    for (double& r : placed) r *= st_.growth_scale;
    const auto x = dem::place_in_cylinder(placed, wall_radius, 0.0, s.height, rng);
    for (int i = 0; i < n; ++i) sys_->add_particle(x[i], placed[i], st_.mat_specimen);
    st_.specimen = n;

    dem::PlaneWall bottom, top;
    bottom.point = Vec3::Zero();
    bottom.normal = Vec3::UnitZ();
    top.point = Vec3(0, 0, s.height);
    top.normal = -Vec3::UnitZ();
    bottom.material = top.material = st_.mat_platen;
    bottom.area = top.area = M_PI * wall_radius * wall_radius;
    st_.bottom = sys_->add_plane_wall(bottom);
    st_.top = sys_->add_plane_wall(top);
    dem::CylinderWall cylinder;
    cylinder.radius = wall_radius;
    cylinder.height = s.height;
    cylinder.material = st_.mat_cylinder;
    st_.cylinder = sys_->add_cylinder_wall(cylinder);

    // Generation time step from the smallest placed sphere with a bound of 16 springs per dof.
    const double m = 4.0 / 3.0 * M_PI * std::pow(s.radius_min * st_.growth_scale, 3) * s.density;
    const double k = std::max(s.normal_stiffness, s.shear_stiffness) * 16.0;
    st_.dt = case_.run.timestep_fraction * std::min(std::sqrt(2.0 * m / k), std::sqrt(0.8 * m / (16.0 * std::max(s.shear_stiffness, 1e-300))));
    if (case_.run.timestep > 0.0) st_.dt = case_.run.timestep;
    st_.stage = TriaxialStage::generate;
    st_.stage_start = 0;
    note("specimen: " + std::to_string(n) + " spheres, radius " + fmt("%.4g", s.radius_min) + "-" + fmt("%.4g", s.radius_max) +
         " m, generation porosity " + fmt("%.4f", generation_porosity(s)) + ", placed at " + fmt("%.3f", st_.growth_scale) +
         " x radius, grown over " + std::to_string(case_.consolidation.growth_steps) + " steps");
  }

  dem::LinearContactParams specimen_contact(double friction) const {
    dem::LinearContactParams p;
    p.normal_stiffness = case_.specimen.normal_stiffness;
    p.shear_stiffness = case_.specimen.shear_stiffness;
    p.friction = friction;
    p.normal_damping_ratio = p.shear_damping_ratio = case_.specimen.damping_ratio;
    return p;
  }
  dem::LinearContactParams wall_contact(double friction) const {
    dem::LinearContactParams p;
    p.normal_stiffness = case_.walls.normal_stiffness;
    p.shear_stiffness = case_.walls.shear_stiffness;
    p.friction = friction;
    p.normal_damping_ratio = p.shear_damping_ratio = case_.walls.damping_ratio;
    return p;
  }
  void set_specimen_friction(double friction) { sys_->set_contact(st_.mat_specimen, st_.mat_specimen, specimen_contact(friction)); }

  bool ball() const { return case_.test.boundary == "ball"; }
  bool fem() const { return case_.test.boundary == "fem"; }
  bool ball_on() const { return st_.membrane_first >= 0; }      // membrane balls are particles
  bool membrane_on() const { return ball_on() || fem_ != nullptr; }
  // The membrane's contact surface lies this far inside its node positions (ball radius or t / 2).
  double surface_offset() const { return fem_ ? 0.5 * case_.membrane.thickness : st_.membrane_ball_radius; }

  void advance() {
    if (fem_) {
      fem_->step(st_.dt);
    } else {
      sys_->step(st_.dt);
    }
  }
  double critical_time_step() { return fem_ ? fem_->critical_time_step() : sys_->critical_time_step(); }
  double bottom_z() const { return sys_->plane_wall(st_.bottom).point.z(); }
  double top_z() const { return sys_->plane_wall(st_.top).point.z(); }
  double wall_radius() const { return sys_->cylinder_wall(st_.cylinder).radius; }

  // Time step = fraction x the engine's critical estimate (or the fixed run.timestep, checked).
  void choose_time_step(const std::string& why) {
    const double critical = critical_time_step();
    if (case_.run.timestep > 0.0) {
      if (case_.run.timestep > critical) {
        throw Error(where(case_, "run.timestep") + "run.timestep = " + fmt("%.6g", case_.run.timestep) +
                    " s is above the stable limit " + fmt("%.6g", critical) + " s (" + why +
                    "); use a smaller value or 0 (automatic)");
      }
      st_.dt = case_.run.timestep;
    } else {
      st_.dt = case_.run.timestep_fraction * critical;
    }
    note("time step " + fmt("%.4g", st_.dt) + " s = " + fmt("%.3g", st_.dt / critical) + " x critical estimate " +
         fmt("%.4g", critical) + " s (" + why + ")");
  }

  // The engine rejects a step above its estimate, which can fall as contacts form: keep a margin.
  void guard_time_step() {
    const double critical = critical_time_step();
    if (st_.dt > 0.9 * critical) {
      if (case_.run.timestep > 0.0) {
        throw Error(where(case_, "run.timestep") + "run.timestep = " + fmt("%.6g", st_.dt) + " s is above the stable limit: 0.9 x the critical estimate " +
                    fmt("%.6g", critical) + " s at step " + std::to_string(sys_->step_count()) + "; use a smaller value or 0 (automatic)");
      }
      st_.dt = case_.run.timestep_fraction * critical;
      note("time step lowered to " + fmt("%.4g", st_.dt) + " s at step " + std::to_string(sys_->step_count()));
    }
  }

  // ------------------------------------------------------------------ stages
  bool generate() {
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

  void set_growth(double fraction) {
    dem::Particles& p = sys_->particles();
    const double scale = st_.growth_scale + (1.0 - st_.growth_scale) * fraction;
    for (int i = 0; i < st_.specimen; ++i) {
      const double r = st_.final_radius[i] * scale;
      if (r == p.radius[i]) continue;
      p.radius[i] = r;
      p.mass[i] = 4.0 / 3.0 * M_PI * r * r * r * case_.specimen.density;
      p.inertia[i] = 0.4 * p.mass[i] * r * r;
    }
    sys_->invalidate_neighbours();
  }

  void begin_consolidation() {
    for (int k : {st_.bottom, st_.top}) {
      dem::PlaneWall& w = sys_->plane_wall(k);
      w.servo = servo();
    }
    sys_->cylinder_wall(st_.cylinder).servo = servo();
    update_wall_geometry();
    choose_time_step("specimen at full size");
    start_stage(TriaxialStage::consolidate);
  }

  dem::Servo servo() const {
    dem::Servo s;
    s.enabled = true;
    s.target_stress = case_.test.confining_stress;
    s.relaxation = case_.consolidation.servo_relaxation;
    s.max_velocity = case_.consolidation.servo_max_velocity;
    return s;
  }

  // Platen areas follow the cylinder radius, the cylinder's contact height the platen distance.
  void update_wall_geometry() {
    const double area = M_PI * wall_radius() * wall_radius();
    sys_->plane_wall(st_.bottom).area = area;
    sys_->plane_wall(st_.top).area = area;
    sys_->cylinder_wall(st_.cylinder).height = top_z() - bottom_z();
  }

  bool consolidate() {
    const auto& cc = case_.consolidation;
    for (;;) {
      if (!poll()) return false;
      const std::int64_t s = sys_->step_count() - st_.stage_start;
      if (s % cc.check_interval == 0) {
        update_wall_geometry();
        guard_time_step();
        const HistoryRow row = measure();
        add_row(row);
        const double target = case_.test.confining_stress;
        const double worst = std::max({std::abs(row.wall_stress_top - target), std::abs(row.wall_stress_bottom - target),
                                       std::abs(row.wall_stress_lateral - target)}) / target;
        if (s > 0 && worst <= cc.stress_tolerance && row.unbalanced_ratio <= cc.unbalanced_force_ratio) {
          st_.consolidated_porosity = row.porosity;
          st_.consolidated_coordination = row.coordination;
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
    for (int k : {st_.bottom, st_.top}) {
      sys_->plane_wall(k).servo.enabled = false;
      sys_->plane_wall(k).velocity.setZero();
    }
    start_stage(TriaxialStage::consolidated);
    return true;
  }

  // The consolidated specimen (checkpointed) gets its lateral boundary for the rest of the test.
  bool start_boundary() {
    set_specimen_friction(case_.specimen.friction);
    if (ball()) {
      install_membrane();
      start_stage(TriaxialStage::install);
    } else if (fem()) {
      install_fem_membrane();
      start_stage(TriaxialStage::install);
    } else {
      begin_shear();
    }
    return true;
  }

  // Membrane material and its contacts exist from the start: the membrane balls join later by
  // editing the state (see install_membrane).
  void add_membrane_material() {
    const MembraneParameters& mp = case_.membrane;
    dem::Material membrane;
    membrane.density = mp.density;
    membrane.local_damping = mp.local_damping;
    st_.mat_membrane = sys_->add_material(membrane);
    dem::LinearContactParams touch;
    touch.normal_stiffness = mp.contact_normal_stiffness;
    touch.shear_stiffness = mp.contact_shear_stiffness;
    touch.friction = mp.contact_friction;
    touch.normal_damping_ratio = touch.shear_damping_ratio = mp.contact_damping_ratio;
    sys_->set_contact(st_.mat_membrane, st_.mat_specimen, touch);
    dem::LinearContactParams self;  // non-bonded membrane balls (wrinkles): as soft as the bonds
    self.normal_stiffness = dem::normal_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    self.shear_stiffness = dem::shear_stiffness(mp.young_modulus, mp.poisson, mp.thickness);
    sys_->set_contact(st_.mat_membrane, st_.mat_membrane, self);
    dem::LinearContactParams off;
    off.normal_stiffness = off_stiffness;
    sys_->set_contact(st_.mat_membrane, st_.mat_platen, off);
    sys_->set_contact(st_.mat_membrane, st_.mat_cylinder, off);
  }

  // The membrane replaces the rigid cylinder: the specimen starts at rest, the wall goes.
  void remove_cylinder_wall() {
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
  void find_bands(const std::vector<Vec3>& nodes) {
    st_.band.clear();
    const double tol = 1e-9 * (top_z() - bottom_z());
    for (int k = 0; k < static_cast<int>(nodes.size()); ++k)
      if (nodes[k].z() <= bottom_z() + tol || nodes[k].z() >= top_z() - tol) st_.band.push_back(k);
  }

  fem::ExplicitMembraneParams fem_params(double mass_scaling) const {
    const MembraneParameters& mp = case_.membrane;
    fem::ExplicitMembraneParams params;
    params.material = {mp.young_modulus, mp.poisson, mp.thickness};
    params.density = mp.density;
    params.mass_scaling = mass_scaling;
    params.local_damping = mp.local_damping;  // as for the membrane balls: a like-for-like comparison
    return params;
  }

  MembraneContactParams fem_contact_params() const {
    const MembraneParameters& mp = case_.membrane;
    MembraneContactParams c;
    c.law.normal_stiffness = mp.contact_normal_stiffness;
    c.law.shear_stiffness = mp.contact_shear_stiffness;
    c.law.friction = mp.contact_friction;
    c.law.normal_damping_ratio = c.law.shear_damping_ratio = mp.contact_damping_ratio;
    c.surface_offset = 0.5 * mp.thickness;
    c.skin = 0.25 * case_.specimen.radius_min;
    return c;
  }

  // FEM membrane on the same hex mesh, its contact surface (t / 2 inside the mid-surface) at the
  // wall radius, held fixed while the specimen settles against it.
  void install_fem_membrane() {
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

  void install_membrane() {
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

  // The bound above can be too optimistic (a ball may touch more particles): raise the membrane's mass
  // while that raises the engine's estimate; stop when something else (specimen contacts) limits it.
  double raise_membrane_mass(double dt_specimen) {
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

  void scale_membrane_mass(dem::Particles& p, double factor) {
    for (int k = 0; k < st_.membrane_count; ++k) {
      p.mass[st_.membrane_first + k] *= factor;
      p.inertia[st_.membrane_first + k] *= factor;
    }
    sys_->invalidate_neighbours();
  }

  // install: membrane fixed, specimen settles. release: pressure on, membrane free between the
  // platens and clamped beyond them, settle.
  bool settle() {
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
  void follow_platens() {
    const double mid = 0.5 * (bottom_z() + top_z());
    const Vec3 vb = sys_->plane_wall(st_.bottom).velocity, vt = sys_->plane_wall(st_.top).velocity;
    const std::vector<Vec3> x = membrane_positions();
    for (int k : st_.band) move_band_node(k, x[k].z() < mid ? vb : vt);
  }

  // A clamped node: fixed radially, moving with its platen.
  void move_band_node(int k, const Vec3& velocity) {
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
  void capture_by_platens() {
    const double zb = bottom_z(), zt = top_z();
    std::vector<char> clamped(st_.membrane_count, 0);
    for (int k : st_.band) clamped[k] = 1;
    const std::vector<Vec3> x = membrane_positions();
    for (int k = 0; k < st_.membrane_count; ++k) {
      if (clamped[k]) continue;
      const double z = x[k].z();
      if (z > zb && z < zt) continue;
      move_band_node(k, sys_->plane_wall(z <= zb ? st_.bottom : st_.top).velocity);
      st_.band.push_back(k);
    }
  }

  // Platen stress over the specimen's mean cross-section V / H (the membrane bulges past R_wall).
  void update_platen_area() {
    const double area = volumes().divergence / (top_z() - bottom_z());
    sys_->plane_wall(st_.bottom).area = area;
    sys_->plane_wall(st_.top).area = area;
  }

  bool pressure_active() const { return membrane_on() && st_.stage != TriaxialStage::install; }

  void release_membrane() {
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

  std::vector<Vec3> membrane_positions() const {
    if (fem_) return fem_->positions();
    const auto& x = sys_->particles().position;
    return {x.begin() + st_.membrane_first, x.begin() + st_.membrane_first + st_.membrane_count};
  }

  // Eq. 27 follower load, recomputed from the current positions every pressure_interval steps.
  void update_pressure(std::int64_t stage_step) {
    if (stage_step % case_.membrane.pressure_interval != 0) return;
    auto f = dem::membrane_pressure_forces(record_.membrane_triangles, membrane_positions(), case_.test.confining_stress);
    if (fem_) {
      fem_->set_pressure_forces(std::move(f));
      return;
    }
    auto& ext = sys_->particles().external_force;
    for (int k = 0; k < st_.membrane_count; ++k) ext[st_.membrane_first + k] = f[k];
  }

  void begin_shear() {
    const double v = case_.test.platen_speed;
    for (int k : {st_.bottom, st_.top}) sys_->plane_wall(k).servo.enabled = false;
    sys_->plane_wall(st_.bottom).velocity = Vec3(0, 0, v);
    sys_->plane_wall(st_.top).velocity = Vec3(0, 0, -v);
    if (membrane_on()) {
      const double mid = 0.5 * (bottom_z() + top_z());
      const std::vector<Vec3> x = membrane_positions();
      for (int k : st_.band) move_band_node(k, Vec3(0, 0, x[k].z() < mid ? v : -v));
      // No second mass raise here: a paper-size T1 whose membrane mass was raised x2.8 at this point blew
      // up twice while shearing (4-6 % strain); the default case without it did not.
    } else {
      update_wall_geometry();  // rigid: the cylinder servo keeps sigma_3 (it never stopped)
    }
    choose_time_step("shearing");
    start_stage(TriaxialStage::shear);
    st_.H0 = top_z() - bottom_z();
    const Volumes vol = volumes();
    st_.V0 = vol.divergence;
    st_.V0_radial = vol.radial;
    st_.next_output = 0.0;
    st_.next_snapshot = 0;
  }

  bool shear() {
    const double final_strain = case_.test.final_axial_strain;
    std::vector<double> snaps = case_.output.snapshot_strains;
    std::sort(snaps.begin(), snaps.end());
    for (;;) {
      if (!poll()) return false;
      const std::int64_t s = sys_->step_count() - st_.stage_start;
      if (membrane_on() && s % update_interval == 0) capture_by_platens();
      if (pressure_active()) update_pressure(s);
      if (!membrane_on() && s % case_.consolidation.check_interval == 0) update_wall_geometry();
      const double strain = dem::axial_strain(st_.H0, top_z() - bottom_z());
      const bool last = strain >= final_strain;
      const bool output = strain >= st_.next_output - 1e-12 || last;
      const bool snapshot = st_.next_snapshot < static_cast<int>(snaps.size()) && strain >= snaps[st_.next_snapshot] - 1e-12;
      if (output || snapshot) {
        if (!membrane_on()) update_wall_geometry();
        const HistoryRow row = measure();
        if (output) {
          add_row(row);
          while (st_.next_output <= strain + 1e-12) st_.next_output += case_.output.strain_interval;
        }
        while (st_.next_snapshot < static_cast<int>(snaps.size()) && strain >= snaps[st_.next_snapshot] - 1e-12) {
          record_.snapshots.push_back(take_snapshot(strain));
          ++st_.next_snapshot;
        }
        if (snapshot) write_triaxial_files(options_.out_dir, record_);
        check_escape();
        guard_time_step();
      }
      if (last) break;
      advance();
    }
    start_stage(TriaxialStage::done);
    return true;
  }

  void start_stage(TriaxialStage s) {
    const std::int64_t steps = sys_->step_count() - st_.stage_start;
    if (steps > 0) {
      note(std::string("stage ") + stage_name(st_.stage) + ": " + std::to_string(steps) + " steps, " +
           std::to_string(sys_->neighbour_builds() - stage_builds_) + " neighbour-list builds, " +
           fmt("%.1f", seconds_since(stage_clock_)) + " s wall");
    }
    st_.stage = s;
    st_.stage_start = sys_->step_count();
    stage_builds_ = sys_->neighbour_builds();
    stage_clock_ = Clock::now();
  }

  // ------------------------------------------------------------------ measurements
  struct Volumes {
    double divergence = 0, radial = 0, bottom_area = 0, top_area = 0;
  };

  Volumes volumes() const {
    Volumes v;
    const double h = top_z() - bottom_z();
    if (membrane_on()) {
      // The specimen side of the membrane: offset by the ball radius or t / 2 (Eqs. 28-29).
      const auto sv = dem::specimen_volume(record_.membrane_triangles, membrane_positions(), bottom_z(), top_z(), surface_offset());
      v = {sv.divergence, sv.radial_polyhedron, sv.bottom_area, sv.top_area};
    } else {
      const double a = M_PI * wall_radius() * wall_radius();
      v = {a * h, a * h, a, a};
    }
    return v;
  }

  struct ContactSets {
    std::vector<Vec3> normals;
    std::vector<double> normal_forces;
    std::vector<std::array<int, 2>> pairs;
    double membrane_radial_force = 0.0;  // N, outward, exerted by the specimen on the membrane
  };

  ContactSets contact_sets() const {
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

  HistoryRow measure() const {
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
    r.q = dem::deviator_stress(r.sigma1, r.sigma3_applied);
    r.p = dem::mean_stress(r.sigma1, r.sigma3_applied);
    const dem::CoordinationNumber z = dem::coordination_number(cs.pairs, st_.specimen);
    r.coordination = z.mean;
    r.coordination_mechanical = z.mechanical;
    if (!cs.normals.empty()) {
      const Eigen::Matrix3d phi = dem::fabric_tensor(cs.normals);
      const dem::PrincipalFabric pf = dem::principal_fabric(phi);
      r.fabric_1 = pf.values[0];
      r.fabric_2 = pf.values[1];
      r.fabric_3 = pf.values[2];
      r.fabric_zz = phi(2, 2);
      r.anisotropy = dem::anisotropy_degree(phi);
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
      r.axial_strain = dem::axial_strain(st_.H0, h);
      r.volumetric_strain = dem::volumetric_strain(st_.V0, vol.divergence);
      r.volumetric_strain_radial = dem::volumetric_strain(st_.V0_radial, vol.radial);
      // Inertial number I = gamma_dot d sqrt(rho / p) with gamma_dot = 2 v / H.
      const double d = 2.0 * radius_sum / std::max(1, st_.specimen);
      r.inertial_number = 2.0 * case_.test.platen_speed / h * d * std::sqrt(case_.specimen.density / std::max(r.p, 1e-30));
    } else {
      r.axial_strain = r.volumetric_strain = r.volumetric_strain_radial = r.inertial_number = nan;
    }
    r.barrelling = membrane_on() ? dem::barrelling(profile()) : 0.0;
    return r;
  }

  dem::MembraneProfile profile() const {
    return dem::membrane_profile(membrane_positions(), bottom_z(), top_z(), static_cast<int>(case_.output.profile_bins));
  }

  Snapshot take_snapshot(double strain) const {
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
      const dem::MembraneProfile pr = profile();
      s.profile_z = pr.z;
      s.profile_radius = pr.radius;
    }
    bool any = false;
    for (double f : cs.normal_forces) any = any || f > 0.0;
    if (any) {
      const dem::ForcePdf pdf = dem::normal_force_pdf(cs.normal_forces, static_cast<int>(case_.output.pdf_bins), case_.output.pdf_max_ratio);
      s.pdf_edges = pdf.bin_edges;
      s.pdf_density = pdf.density;
    }
    return s;
  }

  // A specimen particle outside the membrane (or platens) means the boundary failed: stop.
  void check_escape() {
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

  // ------------------------------------------------------------------ bookkeeping
  void add_row(const HistoryRow& row) {
    record_.history.push_back(row);
    csv_->append(row);
  }

  void note(const std::string& line) {
    record_.notes.push_back(line);
    if (!options_.quiet) std::fprintf(stderr, "triaxial: %s\n", line.c_str());
  }

  // Polled at the top of every step: signals, the test stop, checkpoints and progress.
  bool poll() {
    ++polls_;
    if (StopSignalGuard::stop_requested()) {
      note("signal " + std::to_string(StopSignalGuard::signal_number()) + " received");
      return false;
    }
    if (options_.stop_after_steps >= 0 && sys_->step_count() - origin_step_ >= options_.stop_after_steps) return false;
    if (polls_ % 100 != 0) return true;
    if (case_.output.checkpoint_interval > 0.0 && seconds_since(last_checkpoint_) >= case_.output.checkpoint_interval) checkpoint();
    if (!options_.quiet && case_.output.progress_interval > 0.0 && seconds_since(last_progress_) >= case_.output.progress_interval) progress();
    return true;
  }

  void progress() {
    const double elapsed = seconds_since(last_progress_);
    const double rate = (sys_->step_count() - progress_step_) / std::max(elapsed, 1e-9);
    std::string line = std::string("[") + stage_name(st_.stage) + "] step " + std::to_string(sys_->step_count());
    if (st_.stage == TriaxialStage::shear) {
      const double strain = dem::axial_strain(st_.H0, top_z() - bottom_z());
      const double q = record_.history.empty() ? nan : record_.history.back().q;
      const double strain_rate = (strain - progress_strain_) / std::max(elapsed, 1e-9);
      const double left = strain_rate > 0 ? (case_.test.final_axial_strain - strain) / strain_rate : nan;
      line += "  eps_a " + fmt("%.2f", 100 * strain) + " %  q " + fmt("%.1f", q / 1e3) + " kPa";
      line += "  " + fmt("%.0f", rate) + " steps/s  left ~" + fmt("%.0f", left) + " s";
      progress_strain_ = strain;
    } else {
      const HistoryRow& last = record_.history.back();
      line += "  unbalanced " + fmt("%.3g", last.unbalanced_ratio) + "  porosity " + fmt("%.4f", last.porosity) + "  " +
              fmt("%.0f", rate) + " steps/s";
    }
    std::fprintf(stderr, "%s\n", line.c_str());
    last_progress_ = Clock::now();
    progress_step_ = sys_->step_count();
  }

  void checkpoint() {
    TriaxialCheckpoint cp{sys_->get_state(), st_, record_, std::nullopt};
    if (fem_) cp.fem = fem_->checkpoint();
    write_triaxial_checkpoint(options_.out_dir / checkpoint_file_name, cp);
    last_checkpoint_ = Clock::now();
  }

  TriaxialSummary interrupted() {
    checkpoint();
    write_triaxial_files(options_.out_dir, record_);
    note("interrupted at step " + std::to_string(sys_->step_count()) + "; continue with: flexmem triaxial --resume " +
         options_.out_dir.string());
    return summary(false);
  }

  TriaxialSummary summary(bool finished) const {
    TriaxialSummary s;
    s.finished = finished;
    s.stage = stage_name(st_.stage);
    s.steps = sys_->step_count();
    s.particles = st_.specimen;
    s.membrane_balls = st_.membrane_count;
    s.time_step = st_.dt;
    s.wall_seconds = seconds_since(start_time_);
    const std::int64_t steps_here = sys_->step_count() - (origin_step_ >= 0 ? origin_step_ : sys_->step_count());
    s.particle_steps_per_second = steps_here * static_cast<double>(sys_->particles().size()) / std::max(s.wall_seconds, 1e-9);
    s.consolidated_porosity = st_.consolidated_porosity;
    s.consolidated_coordination = st_.consolidated_coordination;
    for (const HistoryRow& r : record_.history) {
      if (r.stage != TriaxialStage::shear && r.stage != TriaxialStage::done) continue;
      s.final_axial_strain = r.axial_strain;
      s.final_q = r.q;
      s.final_volumetric_strain = r.volumetric_strain;
      s.peak_q = std::max(s.peak_q, r.q);
    }
    s.notes = record_.notes;
    return s;
  }

  TriaxialCase case_;
  TriaxialOptions options_;
  std::unique_ptr<dem::DemSystem> sys_;
  std::unique_ptr<TriaxialFemMembrane> fem_;  // boundary = "fem" after installation (uses *sys_)
  TriaxialDriverState st_;
  TriaxialRecord record_;
  std::unique_ptr<HistoryCsv> csv_;
  Clock::time_point start_time_, last_checkpoint_, last_progress_, stage_clock_ = Clock::now();
  int stage_builds_ = 0;
  int reported_folds_ = 0;  // FEM: folded elements last reported in the notes
  std::int64_t progress_step_ = 0, origin_step_ = -1, polls_ = 0;
  double progress_strain_ = 0.0;
};

}  // namespace

TriaxialSummary run_triaxial(const TriaxialCase& c, const TriaxialOptions& options) {
  Run run(c, options);
  return run.execute();
}

TriaxialSummary continue_consolidated(const std::filesystem::path& consolidated_dir, const TriaxialCase& c,
                                      const TriaxialOptions& options) {
  const std::filesystem::path file = consolidated_dir / checkpoint_file_name;
  if (!std::filesystem::exists(file)) throw Error("no " + file.string() + ": consolidate first (TriaxialOptions::stop_when_consolidated)");
  TriaxialCheckpoint cp = read_triaxial_checkpoint(file);
  const TriaxialCase consolidated = parse_triaxial_case(cp.record.case_toml, file.string() + ":/record/case");
  // Everything up to the end of consolidation must be the same case, or the specimen is not the one asked for.
  TriaxialCase a = consolidated, b = c;
  for (TriaxialCase* x : {&a, &b}) {
    x->run.name.clear();
    x->run.threads = 0;
    x->test.boundary.clear();
  }
  if (to_toml(a) != to_toml(b))
    throw Error("the case differs from the one consolidated in " + consolidated_dir.string() + " in more than run.name, run.threads and test.boundary");
  Run run(std::move(cp), c, options);
  return run.execute();
}

TriaxialSummary resume_triaxial(const std::filesystem::path& dir, const TriaxialOptions& options) {
  if (!std::filesystem::exists(dir / checkpoint_file_name)) {
    throw Error("--resume " + dir.string() + ": no " + std::string(checkpoint_file_name) + " there (was it a flexmem triaxial output folder?)");
  }
  Run run(dir, options);
  return run.execute();
}

}  // namespace flexmem::coupling
