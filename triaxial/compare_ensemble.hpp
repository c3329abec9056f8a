#pragma once
// `flexmem compare --seeds 1-8 --jobs N`: the boundary comparison (compare.hpp) for every seed,
// one flexmem process per seed, N at a time, then the ensemble statistics over the seeds
// (ensemble_statistics.hpp). Layout of DIR:
//   seed-<n>/case.toml      the resolved case of that seed (run.seed = n)
//   seed-<n>/compare.log    the seed's process output
//   seed-<n>/{consolidated,<boundary>...,compare.csv}   as written by `flexmem compare`
//   ensemble_runs.csv, ensemble.csv, ensemble_differences.csv, ensemble_*.png
// Running the same command again starts nothing for a seed whose boundaries all finished and
// resumes the others from their checkpoints.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "triaxial/case.hpp"

namespace flexmem::triaxial {

// "1-8", "3", "1,4,9", "1-4,10-12": distinct seeds in the order given. Throws flexmem::Error
// naming the text for anything else, a reversed range, a seed outside run.seed's range or a
// seed given twice.
std::vector<std::int64_t> parse_seed_list(const std::string& text);

struct CompareEnsembleOptions {
  std::filesystem::path out_dir = "compare-out";
  std::vector<std::string> boundaries;  // validated as for run_comparison
  std::vector<std::int64_t> seeds;
  int jobs = 1;                         // processes at a time, 1..1024
  int threads = -1;                     // per process; -1: automatic (0) with one job, else the machine's cores / jobs (at least 1)
  bool plot = true, quiet = false;
  std::filesystem::path executable;     // the flexmem binary to run per seed
};

struct CompareEnsembleResult {
  std::vector<std::int64_t> reused, ran;  // seeds already finished / run (or continued) now
  std::string figures;                    // note on the figures
};

// Throws flexmem::Error (before starting anything) for bad seeds, jobs or boundaries, or a seed
// folder that holds a run of another case; after the runs, naming every seed that did not finish
// (its log) -- the finished ones are kept and reused next time.
CompareEnsembleResult run_compare_ensemble(const TriaxialCase& c, const CompareEnsembleOptions& options);

// Several cases, each into its own folder (options.out_dir is not used) with its own boundaries
// (empty: options.boundaries), their seeds sharing one pool of options.jobs processes; per case
// what run_compare_ensemble returns, in order. Every case and folder is checked before anything
// starts.
struct EnsembleCase {
  TriaxialCase c;
  std::filesystem::path out_dir;
  std::vector<std::string> boundaries;
};
std::vector<CompareEnsembleResult> run_compare_ensembles(const std::vector<EnsembleCase>& cases, const CompareEnsembleOptions& options);

}  // namespace flexmem::triaxial
