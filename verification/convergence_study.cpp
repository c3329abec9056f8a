#include "verification/convergence_study.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/plot_script.hpp"
#include "verification/case_keys.hpp"
#include "core/error.hpp"

namespace flexmem::verification {
namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

double lateral_rel_error(const VerificationResult& v) {
  auto extra = [&v](const char* name) {
    for (const auto& [key, value] : v.extras)
      if (key == name) return value;
    return std::numeric_limits<double>::quiet_NaN();
  };
  double numeric = extra("elongation"), analytic = extra("elongation_analytic");
  if (std::isnan(numeric)) {
    numeric = extra("radial_displacement_mid");
    analytic = extra("radial_displacement_mid_analytic");
  }
  if (!std::isfinite(numeric) || !(std::abs(analytic) > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (numeric - analytic) / std::abs(analytic);
}

void apply_base_overrides(ConvergenceStudy& study, const std::vector<std::string>& texts) {
  for (const std::string& t : texts) {
    const std::string key = t.substr(0, t.find('='));
    if (key == "load" || key == "model" || key == "ratio") {
      throw Error("--set " + t + ": the convergence study runs every " + key + " of --" + (key == "ratio" ? "ratios" : key + "s") +
                  "; give it there");
    }
  }
  apply_verification_overrides(study.base, texts);
}

std::vector<double> quick_ratios() { return {10, 15, 20}; }

std::string convergence_csv(const std::vector<ConvergenceRow>& rows) {
  std::ostringstream s;
  s << "ratio,actual_ratio,nodes,model,load,numeric,analytic,rel_error,analytic_nominal,rel_error_nominal,seconds,"
       "poisson,area_term,lateral_rel_error\n";
  for (const ConvergenceRow& r : rows) {
    const VerificationResult& v = r.result;
    const double lateral = lateral_rel_error(v);
    s << number(r.ratio) << "," << number(v.actual_ratio) << "," << v.nodes << "," << to_string(r.model) << ","
      << to_string(r.load) << "," << number(v.numeric) << "," << number(v.analytic) << "," << number(v.rel_error)
      << "," << number(v.analytic_nominal) << "," << number(v.rel_error_nominal) << "," << number(v.seconds) << ","
      << number(r.poisson) << "," << (v.area_term ? "on" : "off") << "," << (std::isfinite(lateral) ? number(lateral) : "")
      << "\n";
  }
  return s.str();
}

void plot_convergence(const std::filesystem::path& csv, const std::filesystem::path& png) {
  io::run_plot_script("plot_convergence.py", {csv.string(), png.string()});
}

std::vector<ConvergenceRow> run_convergence_study(const ConvergenceStudy& study, const std::filesystem::path& dir,
                                                  const std::function<void(const ConvergenceRow&)>& progress) {
  if (study.ratios.empty() || study.models.empty() || study.loads.empty())
    throw Error("convergence: ratios, models and loads must each name at least one entry");
  // Every case of the study, validated before any work or output.
  std::vector<VerificationCase> cases;
  const std::vector<double> poissons = study.poissons.empty() ? std::vector<double>{study.base.poisson} : study.poissons;
  for (double poisson : poissons) {
    for (double ratio : study.ratios) {
      for (MembraneModel m : study.models) {
        for (VerificationLoad l : study.loads) {
          VerificationCase c = study.base;
          c.poisson = poisson;
          c.cylinder.ratio = ratio;
          c.cylinder.ball_radius.reset();
          c.model = m;
          c.load = l;
          if (m != MembraneModel::ball) c.area_term = dem::AreaTermMode::automatic;  // the option is the ball's
          validate(c);
          cases.push_back(c);
        }
      }
    }
  }
  io::ensure_writable_directory(dir);
  std::vector<ConvergenceRow> rows;
  for (const VerificationCase& c : cases) {
    ConvergenceRow row{c.cylinder.ratio, c.poisson, c.model, c.load, run_verification(c)};
    row.result.mesh = {};
    row.result.displacements.clear();
    row.result.displacements.shrink_to_fit();
    if (progress) progress(row);
    rows.push_back(std::move(row));
  }
  io::write_file_atomically(dir / "study_case.txt", verification_case_text(study.base));
  io::write_file_atomically(dir / "convergence.csv", convergence_csv(rows));
  if (study.plot) plot_convergence(dir / "convergence.csv", dir / "convergence.png");
  return rows;
}

}  // namespace flexmem::verification
