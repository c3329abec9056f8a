#include "triaxial/ensemble_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/plot_script.hpp"
#include "triaxial/case.hpp"
#include "triaxial/checkpoint.hpp"

namespace flexmem::triaxial {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

bool is_shear(const HistoryRow& r) { return r.stage == TriaxialStage::shear || r.stage == TriaxialStage::done; }

// Linear interpolation of quantity q at axial strain e on rows sorted by strain.
double resample(const std::vector<HistoryRow>& rows, const EnsembleQuantity& q, double e) {
  const auto hi = std::lower_bound(rows.begin(), rows.end(), e, [](const HistoryRow& r, double x) { return r.axial_strain < x; });
  if (hi == rows.begin()) return q.value(*hi);
  if (hi == rows.end()) return q.value(rows.back());
  const HistoryRow& a = *(hi - 1);
  const HistoryRow& b = *hi;
  const double t = b.axial_strain > a.axial_strain ? (e - a.axial_strain) / (b.axial_strain - a.axial_strain) : 0.0;
  return (1.0 - t) * q.value(a) + t * q.value(b);
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string header(const std::string& first, const std::string& mean, const std::string& se) {
  std::string h = first + ",axial_strain,runs";
  for (const EnsembleQuantity& q : ensemble_quantities()) h += "," + q.name + mean + q.unit + "," + q.name + se + q.unit;
  return h + "\n";
}

std::string rows_text(const std::vector<EnsembleCurve>& curves) {
  std::string out;
  for (const EnsembleCurve& c : curves) {
    for (const EnsemblePoint& p : c.points) {
      out += c.label + "," + number(p.axial_strain) + "," + std::to_string(p.runs);
      for (std::size_t k = 0; k < p.mean.size(); ++k) out += "," + number(p.mean[k]) + "," + number(p.standard_error[k]);
      out += "\n";
    }
  }
  return out;
}

}  // namespace

MeanError mean_and_error(const std::vector<double>& values) {
  MeanError r;
  r.n = values.size();
  const double n = static_cast<double>(r.n);
  if (r.n == 0) return {nan, nan, 0};
  for (double v : values) r.mean += v / n;
  if (r.n < 2) {
    r.standard_error = nan;
    return r;
  }
  double ss = 0.0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.standard_error = std::sqrt(ss / (n - 1.0) / n);
  return r;
}

const std::vector<EnsembleQuantity>& ensemble_quantities() {
  static const std::vector<EnsembleQuantity> q = {
      {"q", "_Pa", [](const HistoryRow& r) { return r.q; }},
      {"volumetric_strain", "", [](const HistoryRow& r) { return r.volumetric_strain; }},  // Eq. 31 on the Eq. 28 volume
      {"volumetric_strain_voronoi", "", [](const HistoryRow& r) { return r.volumetric_strain_voronoi; }},
      {"core_porosity_voronoi", "", [](const HistoryRow& r) { return r.core_porosity_voronoi; }},
      {"barrelling", "", [](const HistoryRow& r) { return r.barrelling; }},
      {"anisotropy_a", "", [](const HistoryRow& r) { return r.anisotropy; }},  // Eq. 42
      {"q_mid_height", "_Pa", [](const HistoryRow& r) { return r.q_mid_height; }},  // with the boundary's axial push added back
  };
  return q;
}

EnsembleTables ensemble_statistics(const std::vector<EnsembleSeries>& series, double strain_interval) {
  if (series.empty()) throw Error("ensemble: no runs to average");
  if (!(strain_interval > 0.0)) throw Error("ensemble: the strain interval must be > 0");
  std::vector<std::string> groups;
  std::map<std::string, std::map<std::int64_t, std::vector<HistoryRow>>> by_group;  // group -> seed -> shear rows
  double first = -std::numeric_limits<double>::infinity(), last = std::numeric_limits<double>::infinity();
  for (const EnsembleSeries& s : series) {
    std::vector<HistoryRow> rows;
    for (const HistoryRow& r : s.rows)
      if (is_shear(r) && std::isfinite(r.axial_strain)) rows.push_back(r);
    if (rows.empty()) throw Error("ensemble: the run of group " + s.group + ", seed " + std::to_string(s.seed) + " has no shearing rows");
    std::stable_sort(rows.begin(), rows.end(), [](const HistoryRow& a, const HistoryRow& b) { return a.axial_strain < b.axial_strain; });
    first = std::max(first, rows.front().axial_strain);
    last = std::min(last, rows.back().axial_strain);
    if (!by_group.count(s.group)) groups.push_back(s.group);
    if (by_group[s.group].count(s.seed)) throw Error("ensemble: group " + s.group + " has seed " + std::to_string(s.seed) + " twice");
    by_group[s.group][s.seed] = std::move(rows);
  }
  if (last < first) throw Error("ensemble: the runs share no axial-strain range (one ends at " + number(last) + ", another starts at " + number(first) + ")");
  std::vector<double> grid;
  for (int k = 0; first + k * strain_interval <= last + 1e-9 * strain_interval; ++k) grid.push_back(std::min(first + k * strain_interval, last));

  const auto& quantities = ensemble_quantities();
  // values[group][seed][quantity][grid point]
  std::map<std::string, std::map<std::int64_t, std::vector<std::vector<double>>>> values;
  for (const auto& [group, seeds] : by_group)
    for (const auto& [seed, rows] : seeds)
      for (const EnsembleQuantity& q : quantities) {
        std::vector<double> v;
        for (double e : grid) v.push_back(resample(rows, q, e));
        values[group][seed].push_back(std::move(v));
      }

  auto curve = [&](const std::string& label, const std::vector<std::vector<std::vector<double>>>& runs) {
    EnsembleCurve c{label, {}};
    for (std::size_t g = 0; g < grid.size(); ++g) {
      EnsemblePoint p{grid[g], static_cast<int>(runs.size()), {}, {}};
      for (std::size_t k = 0; k < quantities.size(); ++k) {
        std::vector<double> x;
        for (const auto& run : runs) x.push_back(run[k][g]);
        double m = 0, se = 0;
        const MeanError me = mean_and_error(x);
        m = me.mean;
        se = me.standard_error;
        p.mean.push_back(m);
        p.standard_error.push_back(se);
      }
      c.points.push_back(std::move(p));
    }
    return c;
  };

  EnsembleTables t;
  for (const std::string& group : groups) {
    std::vector<std::vector<std::vector<double>>> runs;
    for (const auto& [seed, v] : values[group]) runs.push_back(v);
    t.groups.push_back(curve(group, runs));
  }
  // Differences paired by seed: with one specimen per seed the specimen-to-specimen scatter cancels.
  for (std::size_t i = 0; i < groups.size(); ++i) {
    for (std::size_t j = i + 1; j < groups.size(); ++j) {
      std::vector<std::vector<std::vector<double>>> runs;
      for (const auto& [seed, b] : values[groups[j]]) {
        const auto a = values[groups[i]].find(seed);
        if (a == values[groups[i]].end()) continue;
        std::vector<std::vector<double>> d = b;
        for (std::size_t k = 0; k < d.size(); ++k)
          for (std::size_t g = 0; g < d[k].size(); ++g) d[k][g] -= a->second[k][g];
        runs.push_back(std::move(d));
      }
      if (!runs.empty()) t.differences.push_back(curve(groups[j] + "-" + groups[i], runs));
    }
  }
  return t;
}

std::string ensemble_csv(const EnsembleTables& t) { return header("group", "_mean", "_se") + rows_text(t.groups); }

std::string ensemble_differences_csv(const EnsembleTables& t) {
  return header("pair", "_diff_mean", "_diff_se") + rows_text(t.differences);
}

std::string ensemble_runs_csv(const std::vector<EnsembleMember>& members) {
  std::string out = "group,seed,run_dir\n";
  for (const EnsembleMember& m : members) out += m.group + "," + std::to_string(m.seed) + "," + m.run_dir.string() + "\n";
  return out;
}

std::vector<EnsembleMember> read_ensemble_runs(const std::filesystem::path& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw Error("cannot read the run list '" + csv_path.string() + "'");
  std::vector<EnsembleMember> members;
  std::string line;
  int number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (number_of_line == 1 || line.empty()) continue;  // the header
    std::stringstream s(line);
    std::string group, seed, dir;
    std::getline(s, group, ',');
    std::getline(s, seed, ',');
    std::getline(s, dir);
    EnsembleMember m;
    m.group = group;
    try {
      std::size_t used = 0;
      m.seed = std::stoll(seed, &used);
      if (used != seed.size()) throw std::invalid_argument(seed);
    } catch (const std::exception&) {
      throw Error(csv_path.string() + ":" + std::to_string(number_of_line) + ": seed '" + seed + "' is not an integer");
    }
    if (group.empty() || dir.empty())
      throw Error(csv_path.string() + ":" + std::to_string(number_of_line) + ": expected group,seed,run_dir");
    m.run_dir = std::filesystem::path(dir).is_absolute() ? std::filesystem::path(dir) : csv_path.parent_path() / dir;
    members.push_back(std::move(m));
  }
  if (members.empty()) throw Error(csv_path.string() + ": lists no runs");
  return members;
}

EnsembleHistories read_ensemble_histories(const std::vector<EnsembleMember>& members) {
  EnsembleHistories h;
  for (const EnsembleMember& m : members) {
    const std::filesystem::path file = m.run_dir / checkpoint_file_name;
    if (!std::filesystem::exists(file)) throw Error("ensemble: " + m.run_dir.string() + " holds no run (no " + checkpoint_file_name + ")");
    TriaxialCheckpoint cp = read_triaxial_checkpoint(file);
    if (cp.driver.stage != TriaxialStage::done)
      throw Error("ensemble: the run in " + m.run_dir.string() + " has not finished (stage " + stage_name(cp.driver.stage) + ")");
    if (h.strain_interval == 0.0)
      h.strain_interval = parse_triaxial_case(cp.record.case_toml, file.string() + ":/record/case").output.strain_interval;
    h.series.push_back({m.group, m.seed, std::move(cp.record.history)});
  }
  return h;
}

std::string write_ensemble_tables(const EnsembleTables& t, const std::filesystem::path& dir, bool plot, const std::string& title) {
  io::ensure_writable_directory(dir);
  io::write_file_atomically(dir / "ensemble.csv", ensemble_csv(t));
  io::write_file_atomically(dir / "ensemble_differences.csv", ensemble_differences_csv(t));
  if (!plot) return "";
  try {
    std::vector<std::string> args = {dir.string()};
    if (!title.empty()) args.insert(args.end(), {"--title", title});
    io::run_plot_script("plot_ensemble.py", args);
    return "figures: ensemble PNGs written to " + dir.string();
  } catch (const Error& e) {
    return std::string("figures: ") + e.what();
  }
}

std::string write_ensemble_statistics(const std::vector<EnsembleMember>& members, const std::filesystem::path& dir, bool plot) {
  const EnsembleHistories h = read_ensemble_histories(members);
  return write_ensemble_tables(ensemble_statistics(h.series, h.strain_interval), dir, plot);
}

}  // namespace flexmem::triaxial
