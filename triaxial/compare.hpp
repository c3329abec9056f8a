#pragma once
// `flexmem compare`: several lateral boundaries (rigid, ball, fem) on one consolidated
// specimen. The specimen is consolidated once (DIR/consolidated), each boundary continues
// from that checkpoint into DIR/<boundary>, and DIR/compare.csv lists per boundary the
// measures of the paper's comparisons. Running the same command again continues: finished
// runs are read back, interrupted ones resumed.
#include <filesystem>
#include <string>
#include <vector>

#include "triaxial/triaxial.hpp"
#include "triaxial/case.hpp"
#include "triaxial/lateral_boundary.hpp"
#include "triaxial/output.hpp"

namespace flexmem::triaxial {

struct CompareOptions {
  std::filesystem::path out_dir = "compare-out";
  std::vector<std::string> boundaries = lateral_boundary_names();  // every boundary
  bool quiet = false;
};

// Measures of one sheared run, from its history (shear rows only).
struct ShearMeasures {
  double peak_q = 0.0, axial_strain_at_peak = 0.0;    // Pa, -
  double final_axial_strain = 0.0, final_q = 0.0;     // -, Pa
  double final_volumetric_strain = 0.0;               // -, Eq. 31 with the Eq. 28 volume (compression +)
  double max_barrelling = 0.0;                        // -, (max - min) / min of the membrane profile radius
  double anisotropy_at_peak = 0.0, max_anisotropy = 0.0;  // Eq. 42
};
// Throws flexmem::Error if `history` has no shear rows.
ShearMeasures shear_measures(const std::vector<HistoryRow>& history);

struct BoundaryComparison {
  std::string boundary;
  std::filesystem::path run_dir;
  ShearMeasures measures;
  double wall_seconds = 0.0;  // s, the run's over all its segments (from its checkpoint), consolidation excluded
  std::int64_t steps = 0;
};

// Throws flexmem::Error naming the entry unless `boundaries` lists known boundaries, each once.
void check_boundary_list(const std::vector<std::string>& boundaries);

// True if the run in `dir` has finished (its checkpoint is in stage done).
bool run_finished(const std::filesystem::path& dir);

// Runs (or continues) the comparison and writes DIR/compare.csv; returns one entry per boundary.
// A finished boundary folder is read back, after checking that it was run with this case.
std::vector<BoundaryComparison> run_comparison(const TriaxialCase& c, const CompareOptions& options);

// compare.csv: one row per boundary, columns named with units.
std::string comparison_csv(const std::vector<BoundaryComparison>& rows);

}  // namespace flexmem::triaxial
