#pragma once
// The triaxial runs behind the report's Figs. 6-14: the paper's cases as seed ensembles of the
// boundary comparison, run the way `flexmem compare CASE --seeds ... --jobs N` runs them
// (triaxial::run_compare_ensembles: one flexmem process per case and seed, N at a time, finished
// seeds reused, interrupted ones resumed from their checkpoints), then read back once for both
// statistics the report shows: the curves (triaxial::ensemble_statistics, mean and standard
// error on a common strain grid, as drawn in the band figures) and the per-run measures behind
// the tables and the claims (triaxial::mean_and_error). The triaxial and the claims section ask
// for the same studies; only the first one computes.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "report/report.hpp"
#include "triaxial/compare.hpp"
#include "triaxial/ensemble_statistics.hpp"

namespace flexmem::report {

struct TriaxialStudy {
  std::string name;                     // T1, T2, thickness
  std::vector<std::string> case_files;  // cases/*.toml, one ensemble each (the file's stem names it)
  std::vector<std::string> boundaries;  // boundaries compared on each specimen
};

// The studies of the paper: T1 and T2 (rigid, ball, fem) and the thickness series M1-M3 (ball).
std::vector<TriaxialStudy> paper_triaxial_studies();

using triaxial::MeanError;  // mean and standard error over the seeds
using triaxial::mean_and_error;

// One (case, boundary) ensemble: the measures of each seed's run, in seed order.
struct EnsembleRuns {
  std::string case_name, boundary;
  std::string label;  // its group in the study's curves: the boundary, or the case in a study of several cases
  std::vector<std::int64_t> seeds;
  std::vector<triaxial::ShearMeasures> measures;
  MeanError of(double triaxial::ShearMeasures::* measure) const;
};

// Mean and standard error over the seeds of f(a's run, b's run) for the same seed (the same
// consolidated specimen, so the specimen-to-specimen scatter cancels, as in ensemble_differences.csv).
MeanError paired(const EnsembleRuns& a, const EnsembleRuns& b,
                 const std::function<double(const triaxial::ShearMeasures&, const triaxial::ShearMeasures&)>& f);

struct StudyResult {
  TriaxialStudy study;
  std::filesystem::path dir;                      // DIR/triaxial/<study>: one folder per case, the study's statistics
  std::vector<triaxial::EnsembleMember> members;  // every run (group = label, run_dir absolute)
  std::vector<EnsembleRuns> ensembles;            // case-major, then boundary
  triaxial::EnsembleTables tables;                // mean and standard error per label against axial strain
  const EnsembleRuns* find(const std::string& case_name, const std::string& boundary) const;
};

// Runs or reuses every case, seed and boundary of `studies` under
// DIR/triaxial/<study>/<case>/seed-<n>/ (all of them in one pool of --jobs processes), then reads
// the finished runs back.
std::vector<StudyResult> run_studies(const std::vector<TriaxialStudy>& studies, const SectionContext& c);

// One study's part of the triaxial section (triaxial_section.cpp): tables of the measures and of
// q and eps_v at a few strains (mean ± standard error), the study's statistics written to
// r.dir (ensemble_runs.csv, ensemble.csv, ensemble_differences.csv), band figures and first-seed
// overlays, each captioned with the command and commit.
std::string triaxial_study_html(const StudyResult& r, const SectionContext& c);

// The `flexmem compare` command that makes (or reuses) one case's ensemble of the report on its own.
std::string compare_command(const TriaxialStudy& study, const std::string& case_file, const SectionContext& c);

}  // namespace flexmem::report
