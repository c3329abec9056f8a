// Construction, the stage loop, restore, checkpoints, progress and the run summary.
#include "triaxial/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <omp.h>

#include "io/atomic_file.hpp"
#include "triaxial/stop_signal.hpp"
#include "triaxial/strains.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

using namespace triaxial_detail;

TriaxialRun::TriaxialRun(const TriaxialCase& c, const TriaxialOptions& o) : case_(c), options_(o) {
  validate(case_);
  io::ensure_writable_directory(options_.out_dir);
  std::error_code ec;
  std::filesystem::remove(options_.out_dir / checkpoint_file_name, ec);  // a fresh run replaces an old one
  record_.name = case_.run.name;
  record_.case_toml = to_toml(case_);
  start_fresh();
}

TriaxialRun::TriaxialRun(const std::filesystem::path& dir, const TriaxialOptions& o) : options_(o) {
  options_.out_dir = dir;
  TriaxialCheckpoint cp = read_triaxial_checkpoint(dir / checkpoint_file_name);
  case_ = parse_triaxial_case(cp.record.case_toml, (dir / "checkpoint.h5:/record/case").string());
  if (options_.threads >= 0) case_.run.threads = options_.threads;
  restore(std::move(cp));
  note("resumed at step " + std::to_string(sys_->step_count()) + " (stage " + stage_name(st_.stage) + ")");
}

namespace {
// The options with the thread count of `c`: the boundary is rebuilt with it when the run is restored.
TriaxialOptions with_threads_of(TriaxialOptions o, const TriaxialCase& c) {
  o.threads = static_cast<int>(c.run.threads);
  return o;
}
}  // namespace

// The run in `dir` carried on to a larger final strain: back into the shear stage if it had finished.
TriaxialRun::TriaxialRun(const std::filesystem::path& dir, const TriaxialCase& longer, const TriaxialOptions& o)
    : TriaxialRun(dir, with_threads_of(o, longer)) {
  if (!extends_case(case_, longer))
    throw Error("the case asked for does not extend the run in " + dir.string() +
                " (only a larger test.final_axial_strain, and snapshots beyond the strain reached, may differ)");
  const double reached = case_.test.final_axial_strain;
  validate(longer);
  case_ = longer;  // the boundary's context refers to case_, so it sees the new final strain too
  record_.case_toml = to_toml(case_);
  if (st_.stage == TriaxialStage::done) {
    // The shear stage's step count (the boundary's update intervals) runs from its first row, at strain 0.
    const auto first = std::find_if(record_.history.begin(), record_.history.end(),
                                    [](const HistoryRow& r) { return r.stage == TriaxialStage::shear; });
    if (first == record_.history.end()) throw Error(dir.string() + ": a finished run without shearing rows cannot be extended");
    st_.stage = TriaxialStage::shear;
    st_.stage_start = static_cast<std::int64_t>(first->step);
  }
  note("extended from test.final_axial_strain = " + fmt("%g", reached) + " to " + fmt("%g", case_.test.final_axial_strain));
}

// A new run in options.out_dir that starts from a consolidated specimen with another boundary.
TriaxialRun::TriaxialRun(TriaxialCheckpoint cp, const TriaxialCase& c, const TriaxialOptions& o) : case_(c), options_(o) {
  validate(case_);
  if (cp.driver.stage != TriaxialStage::consolidated)
    throw Error(std::string("branching needs a checkpoint of a consolidated specimen; this one is in stage ") + stage_name(cp.driver.stage));
  io::ensure_writable_directory(options_.out_dir);
  cp.record.name = case_.run.name;
  cp.record.case_toml = to_toml(case_);
  cp.driver.wall_seconds = 0.0;  // this run's wall time starts here; the consolidation's is the consolidated run's
  restore(std::move(cp));
  note("continuing from the consolidated specimen with boundary = " + case_.test.boundary);
}

// OpenMP's thread count as it was before the run (the automatic count changes it while stepping).
struct OmpThreadsRestore {
  int threads = omp_get_max_threads();
  ~OmpThreadsRestore() { omp_set_num_threads(threads); }
};

TriaxialSummary TriaxialRun::execute() {
  StopSignalGuard guard;
  const OmpThreadsRestore omp_threads;
  threads_ = ThreadCountTuner(static_cast<int>(case_.run.threads), omp_threads.threads, options_.thread_trials);
  sys_->set_threads(static_cast<int>(case_.run.threads));  // this run's count, not the one its checkpoint was written with
  sys_->set_implicit_dashpots(case_.run.dashpots == "implicit");  // likewise: a carried-on run may change it
  csv_ = std::make_unique<HistoryCsv>(options_.out_dir / "history.csv", record_.history);
  start_time_ = last_checkpoint_ = last_progress_ = Clock::now();
  wall_before_ = st_.wall_seconds;
  progress_step_ = origin_step_ = sys_->step_count();
  stage_builds_ = guarded_builds_ = sys_->neighbour_builds();
  stage_clock_ = Clock::now();
  stage_step_seconds_ = 0.0;
  sys_->reset_step_timing();
  progress_strain_ = 0.0;
  // A run killed before its first stage ends can still be resumed.
  if (!std::filesystem::exists(options_.out_dir / checkpoint_file_name)) checkpoint();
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
      record_.snapshots.push_back(take_snapshot(sheared ? triaxial::axial_strain(st_.H0, top_z() - bottom_z()) : nan));
      write_triaxial_files(options_.out_dir, record_);
    } catch (const Error&) {
    }
    throw Error(std::string(e.what()) + "\n(run stopped in stage " + stage_name(st_.stage) + " at step " +
                std::to_string(sys_->step_count()) + "; data written so far is in " + options_.out_dir.string() + ")");
  }
  write_triaxial_files(options_.out_dir, record_);
  return summary(true);
}

void TriaxialRun::restore(TriaxialCheckpoint cp) {
  record_ = std::move(cp.record);
  st_ = cp.driver;
  sys_ = std::make_unique<dem::DemSystem>(cp.dem);
  if (boundary_installed(st_.stage)) {
    boundary_ = make_lateral_boundary(boundary_context());
    boundary_->restore(cp.boundary);
  } else {
    boundary_ = make_consolidation_cell(boundary_context());
  }
}

BoundaryContext TriaxialRun::boundary_context() {
  return {*sys_, case_, st_.cell, [this](const std::string& line) { note(line); }};
}

void TriaxialRun::start_stage(TriaxialStage s) {
  const std::int64_t steps = sys_->step_count() - st_.stage_start;
  if (steps > 0) {
    const std::string shares = dem::describe_step_timing(sys_->step_timing(), stage_step_seconds_);
    // A stage carried on from a checkpoint: the builds, wall time and shares below are this process's only.
    const std::string here = origin_step_ > st_.stage_start
                                 ? " (" + std::to_string(sys_->step_count() - origin_step_) + " in this process)"
                                 : std::string();
    note(std::string("stage ") + stage_name(st_.stage) + ": " + std::to_string(steps) + " steps" + here + ", " +
         std::to_string(sys_->neighbour_builds() - stage_builds_) + " neighbour-list builds, " +
         fmt("%.1f", seconds_since(stage_clock_)) + " s wall" +
         (threads_.automatic() ? " (" + threads_.take_usage() + ")" : std::string()) +
         (shares.empty() ? std::string() : "; step time: " + shares));
  }
  stage_step_seconds_ = 0.0;
  sys_->reset_step_timing();
  threads_.restart();
  st_.stage = s;
  st_.stage_start = sys_->step_count();
  stage_builds_ = sys_->neighbour_builds();
  stage_clock_ = Clock::now();
}

void TriaxialRun::add_row(const HistoryRow& row) {
  record_.history.push_back(row);
  csv_->append(row);
}

void TriaxialRun::note(const std::string& line) {
  record_.notes.push_back(line);
  if (!options_.quiet) std::fprintf(stderr, "triaxial: %s\n", line.c_str());
}

// Polled at the top of every step: signals, the test stop, checkpoints and progress.
bool TriaxialRun::poll() {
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

void TriaxialRun::progress() {
  const double elapsed = seconds_since(last_progress_);
  const double rate = (sys_->step_count() - progress_step_) / std::max(elapsed, 1e-9);
  std::string line = std::string("[") + stage_name(st_.stage) + "] step " + std::to_string(sys_->step_count());
  if (st_.stage == TriaxialStage::shear) {
    const double strain = triaxial::axial_strain(st_.H0, top_z() - bottom_z());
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

void TriaxialRun::checkpoint() {
  st_.wall_seconds = wall_before_ + seconds_since(start_time_);
  TriaxialCheckpoint cp{sys_->get_state(), st_, record_, boundary_->save()};
  write_triaxial_checkpoint(options_.out_dir / checkpoint_file_name, cp);
  last_checkpoint_ = Clock::now();
}

TriaxialSummary TriaxialRun::interrupted() {
  checkpoint();
  write_triaxial_files(options_.out_dir, record_);
  note("interrupted at step " + std::to_string(sys_->step_count()) + "; continue with: flexmem triaxial --resume " +
       options_.out_dir.string());
  return summary(false);
}

TriaxialSummary TriaxialRun::summary(bool finished) const {
  TriaxialSummary s;
  s.finished = finished;
  s.stage = stage_name(st_.stage);
  s.steps = sys_->step_count();
  s.particles = st_.cell.specimen;
  s.membrane_balls = static_cast<std::int64_t>(boundary_->membrane_positions().size());
  s.time_step = st_.dt;
  s.wall_seconds = seconds_since(start_time_);
  s.run_wall_seconds = wall_before_ + s.wall_seconds;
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

}  // namespace flexmem::triaxial
