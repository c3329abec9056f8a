// The clamped-pressure case: the radial displacement profile of each model against classical
// thin-shell theory (boundary layers at both clamps), the reference for the coupled membrane.
#include <cmath>
#include <sstream>

#include "core/error.hpp"

#include "io/atomic_file.hpp"
#include "io/plot_script.hpp"
#include "report/html.hpp"
#include "report/sections.hpp"
#include "verification/cylinder_analytic.hpp"
#include "verification/load_cases.hpp"

namespace flexmem::report {

namespace {

double extra(const verification::VerificationResult& r, const std::string& key) {
  for (const auto& [k, v] : r.extras)
    if (k == key) return v;
  return std::nan("");
}

}  // namespace

std::string clamped_profile_section(const SectionContext& c) {
  using namespace verification;
  const double ratio = c.options.quick ? 20.0 : 35.0;
  std::vector<std::vector<std::string>> rows;
  std::ostringstream csv;
  csv.precision(10);
  csv << "model,z_m,radial_displacement_m,shell_theory_m\n";
  for (MembraneModel model : {MembraneModel::shell, MembraneModel::fem, MembraneModel::ball}) {
    VerificationCase vc;
    vc.load = VerificationLoad::clamped_pressure;
    vc.model = model;
    vc.cylinder.ratio = ratio;
    validate(vc);
    const VerificationResult r = run_verification(vc);
    const meshes::CylinderGeometry& g = r.geometry;
    for (std::size_t k = 0; k < r.profile.z.size(); ++k) {
      const double z = r.profile.z[k] - g.bottom_z;
      csv << to_string(model) << ',' << z << ',' << r.profile.u_r[k] << ','
          << clamped_shell_radial_displacement(z, g.height, vc.pressure, g.perimeter_radius, vc.youngs, vc.poisson,
                                               vc.thickness)
          << '\n';
    }
    std::vector<std::string> row = {to_string(model), html::number(1e6 * r.numeric, "%.4f"),
                                    html::number(1e6 * r.analytic, "%.4f"), html::number(100 * r.rel_error, "%+.3f %%")};
    for (const char* key : {"end_departure_from_shell", "rms_departure_from_shell"}) {
      const double v = extra(r, key);
      row.push_back(std::isnan(v) ? "-" : html::number(100 * v, "%.3f %%"));
    }
    const double peak = extra(r, "peak_over_shell_peak");
    row.push_back(std::isnan(peak) ? "-" : html::number(100 * (peak - 1.0), "%+.3f %%"));
    rows.push_back(row);
  }
  io::write_file_atomically(c.dir / "profile.csv", csv.str());
  std::string note;
  try {
    io::run_plot_script("plot_clamped_profile.py", {(c.dir / "profile.csv").string(), (c.dir / "profile.png").string()});
  } catch (const Error& e) {
    note = std::string("<p class=\"missing\">") + html::escape(e.what()) + "</p>\n";
  }
  const std::string ratio_text = html::number(ratio, "%g");
  std::string body =
      "<p>Internal pressure p = 100 Pa on the §4.6 cylinder with both end rings clamped, R/r = " + ratio_text +
      ". Thin-shell theory (Timoshenko) has a bending boundary layer of length ~1/&beta; at each clamp; the shell "
      "model (CST + DKT) should follow it, the pure membranes (FEM CST and the bonded balls) cannot carry bending and "
      "differ from it near the clamps. Displacements in &micro;m; departures relative to the interior value.</p>\n";
  body += html::table({"model", "mid-height u_r", "shell theory", "error", "max departure near clamps",
                       "rms departure", "peak u_r vs shell peak"},
                      rows);
  body += note;
  const std::string command = "flexmem verify --load clamped-pressure --model shell --ratio " + ratio_text + " --out DIR";
  body += html::figure(c.dir / "profile.png", "Radial displacement profiles against thin-shell theory. Made by " +
                                                  c.invocation + " at commit " + c.commit + "; one model: " + command);
  body += html::command(command);
  return body;
}

}  // namespace flexmem::report
