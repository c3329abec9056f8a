#pragma once
// Mean and standard error over an ensemble of sheared runs (seeds), per group (a boundary, or a
// value of a swept key), on a common axial-strain grid, and the differences between groups
// paired by seed. Written as DIR/ensemble.csv and DIR/ensemble_differences.csv, drawn by
// scripts/plot_ensemble.py with +-1 standard error bands.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "triaxial/output.hpp"

namespace flexmem::triaxial {

// One finished run of the ensemble.
struct EnsembleMember {
  std::string group;                // "rigid", "membrane.thickness=0.0006", ...
  std::int64_t seed = 0;
  std::filesystem::path run_dir;    // a flexmem triaxial output folder
};

// The quantities averaged, as history columns: name in the CSV, unit suffix, and the row's value.
struct EnsembleQuantity {
  std::string name, unit;  // "q", "_Pa"
  double (*value)(const HistoryRow&);
};
const std::vector<EnsembleQuantity>& ensemble_quantities();

// One shear history per member (rows of stage shear or done), in the members' order.
struct EnsembleSeries {
  std::string group;
  std::int64_t seed = 0;
  std::vector<HistoryRow> rows;
};

struct EnsemblePoint {
  double axial_strain = 0.0;
  int runs = 0;
  std::vector<double> mean, standard_error;  // per quantity; standard error NaN with one run
};
struct EnsembleCurve {
  std::string label;  // group, or "b-a" for a difference
  std::vector<EnsemblePoint> points;
};

struct EnsembleTables {
  std::vector<EnsembleCurve> groups;       // in first-appearance order
  std::vector<EnsembleCurve> differences;  // group j minus group i for i < j, over the seeds both have
};

// The common grid runs from the largest first shear strain to the smallest last one in steps of
// `strain_interval`; each history is resampled on it by linear interpolation. Standard error:
// sample standard deviation / sqrt(runs). Throws flexmem::Error for an empty ensemble, a run
// without shear rows, a seed given twice in one group, or runs that share no strain range.
EnsembleTables ensemble_statistics(const std::vector<EnsembleSeries>& series, double strain_interval);

// Mean and standard error of the mean (sample standard deviation / sqrt n; NaN for n < 2).
struct MeanError {
  double mean = 0.0, standard_error = 0.0;
  std::size_t n = 0;
};
MeanError mean_and_error(const std::vector<double>& values);

std::string ensemble_csv(const EnsembleTables& t);              // group,axial_strain,runs,<q>_mean_Pa,<q>_se_Pa,...
std::string ensemble_differences_csv(const EnsembleTables& t);  // pair,axial_strain,runs,<q>_diff_mean_Pa,...

// The runs of an ensemble as CSV (group,seed,run_dir; run_dir relative to the file's folder or absolute).
std::string ensemble_runs_csv(const std::vector<EnsembleMember>& members);
std::vector<EnsembleMember> read_ensemble_runs(const std::filesystem::path& csv_path);

// Every member's history, read from its checkpoint (the run must have finished; throws
// flexmem::Error naming the folder otherwise), in the members' order, and the grid interval:
// the first run's output.strain_interval.
struct EnsembleHistories {
  std::vector<EnsembleSeries> series;
  double strain_interval = 0.0;
};
EnsembleHistories read_ensemble_histories(const std::vector<EnsembleMember>& members);

// Writes DIR/ensemble.csv and DIR/ensemble_differences.csv atomically and, if plot, the figures
// (scripts/plot_ensemble.py, `title` naming the ensemble in theirs; a plotting failure is
// reported in the returned text, not thrown). Returns a one-line note about the figures.
std::string write_ensemble_tables(const EnsembleTables& t, const std::filesystem::path& dir, bool plot,
                                  const std::string& title = "");

// read_ensemble_histories, ensemble_statistics on its grid, write_ensemble_tables.
std::string write_ensemble_statistics(const std::vector<EnsembleMember>& members, const std::filesystem::path& dir, bool plot);

}  // namespace flexmem::triaxial
