#pragma once
// The triaxial driver behind coupling/triaxial.hpp: one object per run, its stages in
//   triaxial_run.cpp              the stage loop, shearing, time step, checkpoints, progress
//   triaxial_specimen.cpp         generation, radius expansion, servo consolidation
//   triaxial_membrane_stages.cpp  ball / FEM membrane installation, release, bands, pressure
//   triaxial_measurements.cpp     history rows, volumes, contacts, snapshots, escape check
// Internal to the coupling layer (apps use triaxial.hpp).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "coupling/membrane_contact.hpp"
#include "triaxial/triaxial.hpp"
#include "triaxial/checkpoint.hpp"
#include "triaxial/fem_membrane.hpp"
#include "triaxial/output.hpp"
#include "triaxial/membrane_profile.hpp"
#include "dem/system.hpp"
#include "fem/explicit_membrane.hpp"

namespace flexmem::triaxial {

namespace triaxial_detail {
using Clock = std::chrono::steady_clock;
inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr std::int64_t update_interval = 10;  // steps between radius-expansion and platen-capture updates

inline std::string fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

// The linear contact law of the case file's sections (specimen, walls, membrane).
inline dem::LinearContactParams linear_law(double normal_stiffness, double shear_stiffness, double friction, double damping_ratio) {
  dem::LinearContactParams p;
  p.normal_stiffness = normal_stiffness;   // N/m
  p.shear_stiffness = shear_stiffness;     // N/m
  p.friction = friction;
  p.normal_damping_ratio = p.shear_damping_ratio = damping_ratio;
  return p;
}

inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace triaxial_detail

class TriaxialRun {
 public:
  // A fresh run of `c` into o.out_dir.
  TriaxialRun(const TriaxialCase& c, const TriaxialOptions& o);
  // The run whose checkpoint is in `dir`, continued there.
  TriaxialRun(const std::filesystem::path& dir, const TriaxialOptions& o);
  // A new run in o.out_dir that starts from a consolidated specimen with another boundary.
  TriaxialRun(TriaxialCheckpoint cp, const TriaxialCase& c, const TriaxialOptions& o);

  // Runs the stages to the end or to an interruption (then checkpointed and resumable).
  TriaxialSummary execute();

 private:
  using Clock = triaxial_detail::Clock;
  using Vec3 = dem::Vec3;

  // ------------------------------------------------------------------ run loop (triaxial_run.cpp)
  void restore(TriaxialCheckpoint cp);
  void advance();  // one coupled step
  bool shear();
  void begin_shear();
  void start_stage(TriaxialStage s);

  // ------------------------------------------------------------------ specimen (triaxial_specimen.cpp)
  void start_fresh();
  dem::LinearContactParams specimen_contact(double friction) const;
  dem::LinearContactParams wall_contact(double friction) const;
  void set_specimen_friction(double friction) { sys_->set_contact(st_.mat_specimen, st_.mat_specimen, specimen_contact(friction)); }

  bool ball() const { return case_.test.boundary == "ball"; }
  bool fem() const { return case_.test.boundary == "fem"; }
  bool ball_on() const { return st_.membrane_first >= 0; }      // membrane balls are particles
  bool membrane_on() const { return ball_on() || fem_ != nullptr; }
  // The membrane's contact surface lies this far inside its node positions (ball radius or t / 2).
  double surface_offset() const { return fem_ ? 0.5 * case_.membrane.thickness : st_.membrane_ball_radius; }

  double critical_time_step() { return fem_ ? fem_->critical_time_step() : sys_->critical_time_step(); }
  double bottom_z() const { return sys_->plane_wall(st_.bottom).point.z(); }
  double top_z() const { return sys_->plane_wall(st_.top).point.z(); }
  double wall_radius() const { return sys_->cylinder_wall(st_.cylinder).radius; }

  // Time step = fraction x the engine's critical estimate (or the fixed run.timestep, checked).
  void choose_time_step(const std::string& why);

  // The engine rejects a step above its estimate, which can fall as contacts form: keep a margin.
  void guard_time_step();

  bool generate();
  void set_growth(double fraction);
  void begin_consolidation();
  dem::Servo servo() const;

  // Platen areas follow the cylinder radius, the cylinder's contact height the platen distance.
  void update_wall_geometry();
  bool consolidate();

  // The consolidated specimen (checkpointed) gets its lateral boundary for the rest of the test.
  bool start_boundary();

  // ------------------------------------------------------------------ membrane (triaxial_membrane_stages.cpp)
  // Membrane material and its contacts exist from the start: the membrane balls join later by
  // editing the state (see install_membrane).
  void add_membrane_material();

  // The membrane replaces the rigid cylinder: the specimen starts at rest, the wall goes.
  void remove_cylinder_wall();

  // Bands: nodes on or beyond the platen planes (the rings sit on them up to mesh rounding).
  void find_bands(const std::vector<Vec3>& nodes);
  fem::ExplicitMembraneParams fem_params(double mass_scaling) const;
  coupling::MembraneContactParams fem_contact_params() const;

  // FEM membrane on the same hex mesh, its contact surface (t / 2 inside the mid-surface) at the
  // wall radius, held fixed while the specimen settles against it.
  void install_fem_membrane();
  void install_membrane();

  // install_membrane's mass bound can be too optimistic (a ball may touch more particles): raise the membrane's mass
  // while that raises the engine's estimate; stop when something else (specimen contacts) limits it.
  double raise_membrane_mass(double dt_specimen);
  void scale_membrane_mass(dem::Particles& p, double factor);

  // install: membrane fixed, specimen settles. release: pressure on, membrane free between the
  // platens and clamped beyond them, settle.
  bool settle();

  // Clamped bands move with their platen (servo-driven during release).
  void follow_platens();

  // A clamped node: fixed radially, moving with its platen.
  void move_band_node(int k, const Vec3& velocity);

  // A free membrane ball that a moving platen has passed lies against the cap's side in the real cell
  // (the model has no cap side and no membrane-platen contact): it joins that platen's clamped band.
  // Without this, pressure pushed such balls into the cap region and a paper-size T1 blew up at 6 %.
  void capture_by_platens();

  // Platen stress over the specimen's mean cross-section V / H (the membrane bulges past R_wall).
  void update_platen_area();
  bool pressure_active() const { return membrane_on() && st_.stage != TriaxialStage::install; }

  void release_membrane();
  std::vector<Vec3> membrane_positions() const;
  Vec3 membrane_node(int k) const;  // one node, without copying the membrane (per-step band updates)

  // Eq. 27 follower load, recomputed from the current positions every pressure_interval steps.
  void update_pressure(std::int64_t stage_step);

  // ------------------------------------------------------------------ measurements (triaxial_measurements.cpp)
  struct Volumes {
    double divergence = 0, radial = 0, bottom_area = 0, top_area = 0;
  };
  Volumes volumes() const;
  struct ContactSets {
    std::vector<Vec3> normals;
    std::vector<double> normal_forces;
    std::vector<std::array<int, 2>> pairs;
    double membrane_radial_force = 0.0;  // N, outward, exerted by the specimen on the membrane
  };
  ContactSets contact_sets() const;
  HistoryRow measure() const;
  triaxial::MembraneProfile profile() const;
  Snapshot take_snapshot(double strain) const;

  // A specimen particle outside the membrane (or platens) means the boundary failed: stop.
  void check_escape();

  // ------------------------------------------------------------------ bookkeeping (triaxial_run.cpp)
  void add_row(const HistoryRow& row);
  void note(const std::string& line);

  // Polled at the top of every step: signals, the test stop, checkpoints and progress.
  bool poll();
  void progress();
  void checkpoint();
  TriaxialSummary interrupted();
  TriaxialSummary summary(bool finished) const;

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

}  // namespace flexmem::triaxial
