#include "triaxial/compare.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "io/atomic_file.hpp"
#include "triaxial/checkpoint.hpp"
#include "triaxial/reuse_run.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

ShearMeasures shear_measures(const std::vector<HistoryRow>& history) {
  ShearMeasures m;
  bool any = false;
  for (const HistoryRow& r : history) {
    if (r.stage != TriaxialStage::shear && r.stage != TriaxialStage::done) continue;
    if (!any || r.q > m.peak_q) {
      m.peak_q = r.q;
      m.axial_strain_at_peak = r.axial_strain;
      m.anisotropy_at_peak = r.anisotropy;
    }
    any = true;
    m.final_axial_strain = r.axial_strain;
    m.final_q = r.q;
    m.final_volumetric_strain = r.volumetric_strain;
    m.max_barrelling = std::max(m.max_barrelling, r.barrelling);
    m.max_anisotropy = std::max(m.max_anisotropy, r.anisotropy);
  }
  if (!any) throw Error("the run has no shearing rows in its history");
  return m;
}

namespace {

bool has_checkpoint(const std::filesystem::path& dir) { return std::filesystem::exists(dir / checkpoint_file_name); }

TriaxialStage checkpoint_stage(const std::filesystem::path& dir) {
  return read_triaxial_checkpoint(dir / checkpoint_file_name).driver.stage;
}

void require_finished(const TriaxialSummary& s, const std::filesystem::path& dir) {
  if (!s.finished) {
    throw Error("interrupted in stage " + s.stage + " at step " + std::to_string(s.steps) + " (" + dir.string() +
                "); run the same flexmem compare command again to continue");
  }
}

}  // namespace

void check_boundary_list(const std::vector<std::string>& boundaries) {
  const std::vector<std::string>& known = lateral_boundary_names();
  std::string allowed;
  for (const std::string& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
  if (boundaries.empty()) throw Error("--boundaries: give at least one of " + allowed);
  for (const std::string& b : boundaries) {
    if (std::find(known.begin(), known.end(), b) == known.end())
      throw Error("--boundaries: '" + b + "' is not a boundary; allowed: " + allowed);
    if (std::count(boundaries.begin(), boundaries.end(), b) > 1)
      throw Error("--boundaries: '" + b + "' is given twice");
  }
}

bool run_finished(const std::filesystem::path& dir) {
  return has_checkpoint(dir) && checkpoint_stage(dir) == TriaxialStage::done;
}

std::vector<BoundaryComparison> run_comparison(const TriaxialCase& c, const CompareOptions& options) {
  check_boundary_list(options.boundaries);
  io::ensure_writable_directory(options.out_dir);
  TriaxialOptions run_options;
  run_options.quiet = options.quiet;

  // 1. One consolidated specimen (reused when a previous call got that far).
  const std::filesystem::path consolidated_dir = options.out_dir / "consolidated";
  TriaxialCase base = boundary_case(c, c.test.boundary);
  base.run.name = c.run.name + "-consolidated";
  if (has_checkpoint(consolidated_dir) && checkpoint_stage(consolidated_dir) == TriaxialStage::consolidated) {
    if (!options.quiet) std::fprintf(stderr, "compare: reusing the consolidated specimen in %s\n", consolidated_dir.c_str());
  } else {
    TriaxialOptions o = run_options;
    o.stop_when_consolidated = true;
    TriaxialSummary s;
    if (has_checkpoint(consolidated_dir)) {
      s = resume_triaxial(consolidated_dir, o);
    } else {
      o.out_dir = consolidated_dir;
      s = run_triaxial(base, o);
    }
    if (s.stage != "consolidated") {
      throw Error("consolidation interrupted (" + consolidated_dir.string() + "); run the same flexmem compare command again to continue");
    }
  }

  // 2. Each boundary from that checkpoint.
  std::vector<BoundaryComparison> rows;
  for (const std::string& boundary : options.boundaries) {
    TriaxialCase bc = boundary_case(c, boundary);
    bc.run.name = c.run.name + "-" + boundary;
    BoundaryComparison row;
    row.boundary = boundary;
    row.run_dir = options.out_dir / boundary;
    TriaxialOptions o = run_options;
    o.out_dir = row.run_dir;
    if (!options.quiet) std::fprintf(stderr, "compare: boundary %s -> %s\n", boundary.c_str(), row.run_dir.c_str());
    if (has_checkpoint(row.run_dir)) {
      const TriaxialCase stored = stored_case(row.run_dir);
      if (extends_case(stored, bc)) {  // a longer test than the stored run's: carried on from where it stopped
        require_finished(extend_triaxial(row.run_dir, bc, o), row.run_dir);
      } else {
        require_same_case(to_toml(stored), bc, row.run_dir);  // before resuming, not after
        if (checkpoint_stage(row.run_dir) != TriaxialStage::done) require_finished(resume_triaxial(row.run_dir, o), row.run_dir);
      }
    } else {
      require_finished(continue_consolidated(consolidated_dir, bc, o), row.run_dir);
    }
    const TriaxialCheckpoint done = read_triaxial_checkpoint(row.run_dir / checkpoint_file_name);
    require_same_case(done.record.case_toml, bc, row.run_dir);
    row.steps = done.dem.step;
    row.wall_seconds = done.driver.wall_seconds;  // every segment's, whether it ran now, was resumed or is reused
    row.measures = shear_measures(done.record.history);
    rows.push_back(row);
    io::write_file_atomically(options.out_dir / "compare.csv", comparison_csv(rows));  // grows as runs finish
  }
  return rows;
}

std::string comparison_csv(const std::vector<BoundaryComparison>& rows) {
  std::ostringstream out;
  out << "boundary,peak_q_Pa,axial_strain_at_peak,final_axial_strain,final_q_Pa,final_volumetric_strain,"
         "max_barrelling,anisotropy_at_peak,max_anisotropy,steps,wall_seconds\n";
  out.precision(9);
  for (const BoundaryComparison& r : rows) {
    const ShearMeasures& m = r.measures;
    out << r.boundary << ',' << m.peak_q << ',' << m.axial_strain_at_peak << ',' << m.final_axial_strain << ',' << m.final_q << ','
        << m.final_volumetric_strain << ',' << m.max_barrelling << ',' << m.anisotropy_at_peak << ',' << m.max_anisotropy << ','
        << r.steps << ',' << r.wall_seconds << '\n';
  }
  return out.str();
}

}  // namespace flexmem::triaxial
