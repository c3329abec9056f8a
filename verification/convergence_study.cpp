#include "verification/convergence_study.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/plot_script.hpp"
#include "core/error.hpp"

namespace flexmem::verification {
namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::vector<double> quick_ratios() { return {10, 15, 20}; }

std::string convergence_csv(const std::vector<ConvergenceRow>& rows) {
  std::ostringstream s;
  s << "ratio,actual_ratio,nodes,model,load,numeric,analytic,rel_error,analytic_nominal,rel_error_nominal,seconds\n";
  for (const ConvergenceRow& r : rows) {
    const VerificationResult& v = r.result;
    s << number(r.ratio) << "," << number(v.actual_ratio) << "," << v.nodes << "," << to_string(r.model) << ","
      << to_string(r.load) << "," << number(v.numeric) << "," << number(v.analytic) << "," << number(v.rel_error)
      << "," << number(v.analytic_nominal) << "," << number(v.rel_error_nominal) << "," << number(v.seconds) << "\n";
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
  for (double ratio : study.ratios) {
    for (MembraneModel m : study.models) {
      for (VerificationLoad l : study.loads) {
        VerificationCase c = study.base;
        c.cylinder.ratio = ratio;
        c.cylinder.ball_radius.reset();
        c.model = m;
        c.load = l;
        validate(c);
        cases.push_back(c);
      }
    }
  }
  io::ensure_writable_directory(dir);
  std::vector<ConvergenceRow> rows;
  for (const VerificationCase& c : cases) {
    ConvergenceRow row{c.cylinder.ratio, c.model, c.load, run_verification(c)};
    row.result.mesh = {};
    row.result.displacements.clear();
    row.result.displacements.shrink_to_fit();
    if (progress) progress(row);
    rows.push_back(std::move(row));
  }
  io::write_file_atomically(dir / "convergence.csv", convergence_csv(rows));
  if (study.plot) plot_convergence(dir / "convergence.csv", dir / "convergence.png");
  return rows;
}

}  // namespace flexmem::verification
