#include "triaxial/sweep_workflow.hpp"

#include <algorithm>
#include <map>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "triaxial/case.hpp"
#include "triaxial/ensemble_statistics.hpp"

namespace flexmem::triaxial {
namespace {

// Python string literal (the Snakefile is Python).
std::string py(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
  return out + "\"";
}

std::string py_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + py(items[i]);
  return out + "]";
}

std::string group_folder(std::size_t k) { return "g" + std::to_string(k); }

TriaxialCase read_case(const SweepOptions& o, const std::vector<std::string>& set) {
  const std::vector<CaseOverride> overrides = parse_case_overrides(set);
  return load_triaxial_case(o.case_file, overrides, o.quick);
}

}  // namespace

SweepAxis parse_sweep_axis(const std::string& text) {
  const std::string shown = "--vary " + text + ": ";
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw Error(shown + "expected key=v1,v2,..., for example --vary membrane.thickness=0.3e-3,0.6e-3");
  SweepAxis axis{text.substr(0, eq), {}};
  std::string item;
  int depth = 0;
  bool quoted = false;
  const std::string list = text.substr(eq + 1);
  for (char ch : list) {
    if (ch == '"') quoted = !quoted;
    if (!quoted && ch == '[') ++depth;
    if (!quoted && ch == ']') --depth;
    if (depth < 0) throw Error(shown + "']' without '['");
    if (ch == ',' && depth == 0 && !quoted) {
      axis.values.push_back(item);
      item.clear();
    } else {
      item += ch;
    }
  }
  if (depth != 0 || quoted) throw Error(shown + (quoted ? "a '\"' is not closed" : "a '[' is not closed"));
  axis.values.push_back(item);
  for (const std::string& v : axis.values)
    if (v.find_first_not_of(" \t") == std::string::npos)
      throw Error(shown + "an empty value in the list '" + list + "'; give the values as v1,v2,...");
  for (std::size_t i = 0; i < axis.values.size(); ++i)
    if (std::count(axis.values.begin(), axis.values.end(), axis.values[i]) > 1)
      throw Error(shown + "the value " + axis.values[i] + " is given twice");
  return axis;
}

std::vector<SweepRun> plan_sweep(const SweepOptions& o) {
  if (o.vary.empty()) throw Error("sweep: give at least one --vary key=v1,v2,...");
  for (std::size_t i = 0; i < o.vary.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (o.vary[i].key == o.vary[j].key) throw Error("--vary " + o.vary[i].key + ": the key is varied twice");
    if (o.vary[i].key == "run.seed" && !o.seeds.empty()) throw Error("--vary run.seed: give the seeds with --seeds alone");
  }
  // Every combination of the axes' values, the first axis slowest.
  std::vector<std::vector<std::string>> groups{{}};
  for (const SweepAxis& axis : o.vary) {
    std::vector<std::vector<std::string>> next;
    for (const auto& g : groups)
      for (const std::string& v : axis.values) {
        auto h = g;
        h.push_back(axis.key + "=" + v);
        next.push_back(std::move(h));
      }
    groups = std::move(next);
  }
  const TriaxialCase base = read_case(o, o.set);
  // Each value on its own first, so that an unknown key or a bad value is reported against its --vary.
  for (const SweepAxis& axis : o.vary) {
    for (const std::string& v : axis.values) {
      std::vector<std::string> set = o.set;
      set.push_back(axis.key + "=" + v);
      try {
        read_case(o, set);
      } catch (const Error& e) {
        std::string list;
        for (const std::string& x : axis.values) list += (list.empty() ? "" : ",") + x;
        throw Error("--vary " + axis.key + "=" + list + ": " + e.what());
      }
    }
  }
  const std::vector<std::int64_t> seeds = o.seeds.empty() ? std::vector<std::int64_t>{base.run.seed} : o.seeds;
  std::vector<SweepRun> runs;
  for (const auto& g : groups) {
    std::string label;
    for (const std::string& kv : g) label += (label.empty() ? "" : " ") + kv;
    std::replace(label.begin(), label.end(), ',', ' ');  // the label is one CSV cell
    std::vector<std::string> set = o.set;
    set.insert(set.end(), g.begin(), g.end());
    try {
      read_case(o, set);
    } catch (const Error& e) {
      throw Error("sweep, the run with " + label + ": " + e.what());
    }
    for (std::int64_t seed : seeds) runs.push_back({label, seed, g});
  }
  return runs;
}

std::vector<SweepRun> write_sweep_workflow(const SweepOptions& o) {
  const std::vector<SweepRun> runs = plan_sweep(o);
  if (o.executable.empty() || !std::filesystem::exists(o.executable))
    throw Error("sweep: cannot find the flexmem executable '" + o.executable.string() + "' for the jobs");
  // Groups in order of first appearance, each with its folder g<k>.
  std::vector<std::string> labels;
  std::map<std::string, std::vector<std::string>> group_set;
  std::vector<std::int64_t> seeds;
  for (const SweepRun& r : runs) {
    if (!group_set.count(r.group)) labels.push_back(r.group);
    group_set[r.group] = r.set;
    if (std::find(seeds.begin(), seeds.end(), r.seed) == seeds.end()) seeds.push_back(r.seed);
  }
  std::vector<std::string> common;
  if (!o.case_file.empty()) common.push_back(std::filesystem::absolute(o.case_file).string());
  for (const std::string& s : o.set) {
    common.push_back("--set");
    common.push_back(s);
  }
  if (o.quick) common.push_back("--quick");

  std::string groups_py = "{\n";
  std::string labels_py = "{\n";
  for (std::size_t k = 0; k < labels.size(); ++k) {
    std::vector<std::string> args;
    for (const std::string& s : group_set[labels[k]]) {
      args.push_back("--set");
      args.push_back(s);
    }
    groups_py += "    " + py(group_folder(k)) + ": " + py_list(args) + ",\n";
    labels_py += "    " + py(group_folder(k)) + ": " + py(labels[k]) + ",\n";
  }
  groups_py += "}";
  labels_py += "}";
  std::string seeds_py = "[";
  for (std::size_t i = 0; i < seeds.size(); ++i) seeds_py += (i ? ", " : "") + std::to_string(seeds[i]);
  seeds_py += "]";

  std::string s;
  s += "# Snakemake workflow written by `flexmem sweep`: one `flexmem triaxial ... --set ...` job per value and\n"
       "# seed (runs/g<k>/seed-<n>/), then `flexmem ensemble` (mean and standard error per value).\n"
       "#   here:   snakemake --cores 4\n"
       "#   SLURM:  snakemake --jobs 64 --cluster \"sbatch --cpus-per-task={threads} --time=48:00:00\"\n"
       "#           (or snakemake --slurm --jobs 64 --default-resources slurm_partition=... runtime=2880)\n"
       "# A finished job is not rerun; an interrupted one continues from its checkpoint (--reuse).\n"
       "# --config flexmem=PATH runs another flexmem binary, --config threads=N gives each job N threads.\n"
       "import shlex\n\n";
  s += "FLEXMEM = config.get(\"flexmem\", " + py(std::filesystem::absolute(o.executable).string()) + ")\n";
  s += "COMMON = " + py_list(common) + "\n";
  s += "GROUPS = " + groups_py + "\n";
  s += "LABELS = " + labels_py + "\n";
  s += "SEEDS = " + seeds_py + "\n\n";
  s += "wildcard_constraints:\n    group=\"g[0-9]+\",\n    seed=\"[0-9]+\"\n\n";
  s += "rule all:\n    input: \"ensemble.csv\"\n\n";
  s += "rule triaxial:\n"
       "    output: touch(\"runs/{group}/seed-{seed}.done\")\n"
       "    log: \"runs/{group}/seed-{seed}.log\"\n"
       "    threads: int(config.get(\"threads\", 1))\n"
       "    params:\n"
       "        flexmem=lambda w: shlex.quote(FLEXMEM),\n"
       "        args=lambda w: \" \".join(shlex.quote(a) for a in COMMON + GROUPS[w.group] + [\"--set\", \"run.seed=\" + w.seed])\n"
       "    shell:\n"
       "        \"{params.flexmem} triaxial {params.args} --reuse --threads {threads} --no-plots --quiet \"\n"
       "        \"--out runs/{wildcards.group}/seed-{wildcards.seed} > {log} 2>&1\"\n\n";
  s += "rule ensemble:\n"
       "    input: expand(\"runs/{group}/seed-{seed}.done\", group=GROUPS, seed=SEEDS)\n"
       "    output: \"ensemble.csv\", \"ensemble_differences.csv\"\n"
       "    params: flexmem=shlex.quote(FLEXMEM)\n"
       "    shell: \"{params.flexmem} ensemble ensemble_runs.csv --out .\"\n";

  std::vector<EnsembleMember> members;
  for (const SweepRun& r : runs) {
    const auto k = static_cast<std::size_t>(std::find(labels.begin(), labels.end(), r.group) - labels.begin());
    members.push_back({r.group, r.seed, std::filesystem::path("runs") / group_folder(k) / ("seed-" + std::to_string(r.seed))});
  }
  io::ensure_writable_directory(o.out_dir);
  io::write_file_atomically(o.out_dir / "ensemble_runs.csv", ensemble_runs_csv(members));
  io::write_file_atomically(o.out_dir / "Snakefile", s);
  return runs;
}

}  // namespace flexmem::triaxial
