#include "triaxial/compare_ensemble.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/child_processes.hpp"
#include "triaxial/compare.hpp"
#include "triaxial/ensemble_statistics.hpp"
#include "triaxial/reuse_run.hpp"
#include "triaxial/stop_signal.hpp"

namespace flexmem::triaxial {
namespace {

std::int64_t seed_number(const std::string& text, const std::string& whole) {
  const std::string hint = "--seeds " + whole + ": ";
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    throw Error(hint + "'" + text + "' is not a seed; give seeds as 1-8, 3 or 1,4,9 (non-negative integers)");
  if (text.size() > 16 || std::stod(text) > 9.0e15) throw Error(hint + "seed " + text + " is outside run.seed's range [0, 9e15]");
  return std::stoll(text);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string seed_folder(std::int64_t seed) { return "seed-" + std::to_string(seed); }

}  // namespace

std::vector<std::int64_t> parse_seed_list(const std::string& text) {
  std::vector<std::int64_t> seeds;
  if (text.empty()) throw Error("--seeds: empty; give seeds as 1-8, 3 or 1,4,9");
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto dash = item.find('-');
    std::int64_t lo = 0, hi = 0;
    if (dash == std::string::npos) {
      lo = hi = seed_number(item, text);
    } else {
      lo = seed_number(item.substr(0, dash), text);
      hi = seed_number(item.substr(dash + 1), text);
      if (hi < lo) throw Error("--seeds " + text + ": the range " + item + " runs backwards; write " + std::to_string(hi) + "-" + std::to_string(lo));
      if (hi - lo >= 100000) throw Error("--seeds " + text + ": the range " + item + " holds " + std::to_string(hi - lo + 1) + " seeds; at most 100000");
    }
    for (std::int64_t s = lo; s <= hi; ++s) {
      if (std::find(seeds.begin(), seeds.end(), s) != seeds.end())
        throw Error("--seeds " + text + ": seed " + std::to_string(s) + " is given twice");
      seeds.push_back(s);
    }
  }
  if (text.back() == ',') throw Error("--seeds " + text + ": ends with ','");
  return seeds;
}

CompareEnsembleResult run_compare_ensemble(const TriaxialCase& c, const CompareEnsembleOptions& options) {
  return run_compare_ensembles({{c, options.out_dir, options.boundaries}}, options).front();
}

std::vector<CompareEnsembleResult> run_compare_ensembles(const std::vector<EnsembleCase>& cases, const CompareEnsembleOptions& options) {
  const auto boundaries_of = [&](const EnsembleCase& e) -> const std::vector<std::string>& {
    return e.boundaries.empty() ? options.boundaries : e.boundaries;
  };
  for (const EnsembleCase& e : cases) check_boundary_list(boundaries_of(e));
  if (options.seeds.empty()) throw Error("--seeds: give at least one seed");
  if (options.jobs < 1 || options.jobs > 1024)
    throw Error("--jobs " + std::to_string(options.jobs) + ": the number of processes at a time must be in [1, 1024]");
  if (options.executable.empty() || !std::filesystem::exists(options.executable))
    throw Error("compare --seeds: cannot find the flexmem executable '" + options.executable.string() + "' to run the seeds");
  for (const EnsembleCase& e : cases) validate(e.c, boundaries_of(e));
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // One job at a time: the automatic count (0: the fastest of all cores, half of them, ..., 1);
  // several: the cores shared out among them.
  const int threads = options.threads >= 0 ? options.threads : options.jobs == 1 ? 0 : std::max(1, hardware / options.jobs);

  // Every seed's resolved case; a folder that holds another case is an error before anything starts.
  struct Seed {
    std::size_t which;  // index into cases
    std::int64_t seed;
    std::filesystem::path dir;
    std::string case_toml;
    bool finished;
  };
  std::vector<Seed> seeds;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    for (std::int64_t seed : options.seeds) {
      TriaxialCase s = cases[k].c;
      s.run.seed = seed;
      s.run.threads = 0;  // chosen per process (--threads); results do not depend on it
      const std::filesystem::path dir = cases[k].out_dir / seed_folder(seed);
      const std::string text = to_toml(s);
      const std::filesystem::path file = dir / "case.toml";
      // A seed run to a smaller final strain is carried on (extends_case); any other case is refused.
      bool extended = false;
      if (std::filesystem::exists(file) && slurp(file) != text) {
        extended = extends_case(parse_triaxial_case(slurp(file), file.string(), {}, boundaries_of(cases[k])), s);
        if (!extended)
          throw Error(file.string() + " holds another case than the one asked for (seed " + std::to_string(seed) +
                      "); give another --out or remove " + dir.string());
      }
      bool finished = std::filesystem::exists(file) && !extended;
      // Finished to this case's final strain: a run carried on by an interrupted longer call still ends earlier.
      for (const std::string& b : boundaries_of(cases[k]))
        finished = finished && run_finished(dir / b) && stored_case(dir / b).test.final_axial_strain == s.test.final_axial_strain;
      seeds.push_back({k, seed, dir, text, finished});
    }
  }

  for (const EnsembleCase& e : cases) io::ensure_writable_directory(e.out_dir);
  std::vector<CompareEnsembleResult> results(cases.size());
  std::vector<io::ChildCommand> commands;
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const Seed& s = seeds[i];
    std::string boundary_list;
    for (const std::string& b : boundaries_of(cases[s.which])) boundary_list += (boundary_list.empty() ? "" : ",") + b;
    if (s.finished) {
      results[s.which].reused.push_back(s.seed);
      continue;
    }
    // The seed's folder and case file only when its process starts (a long --seeds range that is
    // interrupted leaves no empty folders behind).
    auto prepare = [dir = s.dir, text = s.case_toml] {
      io::ensure_writable_directory(dir);
      if (!std::filesystem::exists(dir / "case.toml") || slurp(dir / "case.toml") != text) io::write_file_atomically(dir / "case.toml", text);
    };
    commands.push_back({{options.executable.string(), "compare", (s.dir / "case.toml").string(), "--out", s.dir.string(),
                         "--boundaries", boundary_list, "--threads", std::to_string(threads), "--no-plots", "--quiet"},
                        s.dir / "compare.log", prepare});
    pending.push_back(i);
  }
  // One case names its seeds by number (as compare --seeds always did), several by folder.
  const auto name = [&](const Seed& s) {
    return cases.size() == 1 ? "seed " + std::to_string(s.seed) : s.dir.string();
  };
  if (!options.quiet) {
    std::fprintf(stderr, "compare: %zu seeds finished before, %zu to run, %d at a time with %s each\n",
                 seeds.size() - pending.size(), pending.size(), options.jobs,
                 threads == 0 ? "the automatic thread count" : (std::to_string(threads) + " threads").c_str());
  }

  std::string failures;
  {
    StopSignalGuard guard;  // SIGINT/SIGTERM is passed on to the seed processes: they checkpoint, and we wait for them
    const std::vector<int> codes = io::run_child_processes(
        commands, options.jobs, [] { return StopSignalGuard::signal_number(); },
        [&](std::size_t k, int code) {
          if (!options.quiet)
            std::fprintf(stderr, "compare: %s %s\n", name(seeds[pending[k]]).c_str(),
                         code == 0 ? "finished" : ("stopped (exit " + std::to_string(code) + ")").c_str());
        });
    for (std::size_t k = 0; k < codes.size(); ++k) {
      const Seed& s = seeds[pending[k]];
      if (codes[k] == 0) {
        results[s.which].ran.push_back(s.seed);
      } else {
        failures += "\n  " + name(s) + ": " +
                    (codes[k] < 0 ? std::string("not started (interrupted)") : "exit " + std::to_string(codes[k]) + ", see " + (s.dir / "compare.log").string());
      }
    }
  }
  if (!failures.empty()) {
    throw Error("not every seed finished (the finished runs are kept, the others continue from their checkpoints when the "
                "same command is run again):" + failures);
  }

  for (std::size_t k = 0; k < cases.size(); ++k) {
    std::vector<EnsembleMember> members;
    for (const Seed& s : seeds)
      if (s.which == k)
        for (const std::string& b : boundaries_of(cases[k])) members.push_back({b, s.seed, std::filesystem::path(seed_folder(s.seed)) / b});
    io::write_file_atomically(cases[k].out_dir / "ensemble_runs.csv", ensemble_runs_csv(members));
    for (EnsembleMember& m : members) m.run_dir = cases[k].out_dir / m.run_dir;
    results[k].figures = write_ensemble_statistics(members, cases[k].out_dir, options.plot);
  }
  return results;
}

}  // namespace flexmem::triaxial
