#pragma once
// `flexmem sweep`: a study over case keys written as a Snakemake workflow. DIR/Snakefile has one
// job per (value combination, seed), each a `flexmem triaxial CASE --set ... --reuse` run into
// DIR/runs/g<k>/seed-<n>/, and a final rule that runs `flexmem ensemble` over them (mean and
// standard error per value, ensemble_statistics.hpp). DIR/ensemble_runs.csv lists the runs.
// Every combination is read and validated before anything is written.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace flexmem::triaxial {

// One --vary key=v1,v2,...: the values as TOML texts (commas inside [...] or "..." belong to the value).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};
// Throws flexmem::Error naming the text for a missing '=', an empty list or value, or an unclosed [ or ".
SweepAxis parse_sweep_axis(const std::string& text);

struct SweepOptions {
  std::filesystem::path case_file;   // "" = the built-in default case
  std::vector<std::string> set;      // --set for every run
  std::vector<SweepAxis> vary;       // the runs are every combination of their values
  std::vector<std::int64_t> seeds;   // empty: the case's run.seed only
  bool quick = false;
  std::filesystem::path out_dir, executable;  // the folder of the workflow; the flexmem binary the jobs run
};

struct SweepRun {
  std::string group;                 // "membrane.thickness=0.0006" (several keys: joined by ' ')
  std::int64_t seed = 0;
  std::vector<std::string> set;      // the group's key=value overrides
};

// The runs of the sweep, validated: each combination's case is read with its overrides (and
// --quick); an unknown key or a value that does not parse or is out of range is an error naming
// the --vary, the key and the value.
std::vector<SweepRun> plan_sweep(const SweepOptions& options);

// Plans, then writes DIR/Snakefile and DIR/ensemble_runs.csv (atomically). Returns the runs.
std::vector<SweepRun> write_sweep_workflow(const SweepOptions& options);

}  // namespace flexmem::triaxial
