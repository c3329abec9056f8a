#pragma once
// The triaxial runs behind the report's Figs. 6-14: the paper's cases, each boundary of a case on
// one consolidated specimen per seed (triaxial::run_comparison), for every seed of the report.
// Finished runs are read back, interrupted ones resumed, so the triaxial and claims sections can
// both ask for the same study and only the first one computes.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "report/report.hpp"
#include "triaxial/compare.hpp"
#include "triaxial/ensemble_statistics.hpp"

namespace flexmem::report {

struct TriaxialStudy {
  std::string name;                     // T1, T2, thickness
  std::vector<std::string> case_files;  // cases/*.toml, one ensemble each (the case's run.name labels it)
  std::vector<std::string> boundaries;  // boundaries compared on each specimen
};

// The studies of the paper: T1 and T2 (rigid, ball, fem) and the thickness series M1-M3 (ball).
std::vector<TriaxialStudy> paper_triaxial_studies();

using triaxial::MeanError;       // mean and standard error over the seeds
using triaxial::mean_and_error;

// One (case, boundary) ensemble: one BoundaryComparison per seed, seed order.
struct EnsembleRuns {
  std::string case_name, boundary;
  std::vector<triaxial::BoundaryComparison> runs;
  MeanError of(double triaxial::ShearMeasures::* measure) const;
};

struct StudyResult {
  TriaxialStudy study;
  std::vector<EnsembleRuns> ensembles;              // case-major, then boundary
  std::vector<std::filesystem::path> first_seed_dirs;  // one run folder per ensemble, for overlay figures
  const EnsembleRuns* find(const std::string& case_name, const std::string& boundary) const;
};

// Runs or reads back every seed of `study` under DIR/triaxial/<study>/<case>/seed-<n>/.
StudyResult run_study(const TriaxialStudy& study, const SectionContext& c);

}  // namespace flexmem::report
