// Fig. 5 done right: the static radius-ratio study of the three membrane models under tension
// and free pressure, each against its closed form (verification/convergence_study).
#include <cmath>
#include <map>

#include "report/html.hpp"
#include "report/sections.hpp"
#include "verification/convergence_study.hpp"

namespace flexmem::report {

std::string radius_ratio_section(const SectionContext& c) {
  using namespace verification;
  ConvergenceStudy study;
  if (c.options.quick) study.ratios = quick_ratios();
  study.models = {MembraneModel::ball, MembraneModel::fem, MembraneModel::shell};
  study.loads = {VerificationLoad::tension, VerificationLoad::pressure};
  study.plot = true;
  const std::vector<ConvergenceRow> rows = run_convergence_study(study, c.dir, [](const ConvergenceRow&) {});

  std::string ratios;
  for (double r : study.ratios) ratios += (ratios.empty() ? "" : ",") + html::number(r, "%g");
  const std::string command =
      "flexmem convergence --ratios " + ratios + " --models ball,fem,shell --loads tension,pressure --out DIR";

  // One row per model and load, one column per ratio: the relative error against the closed form
  // for the mesh's actual dimensions.
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> table;
  for (const ConvergenceRow& r : rows)
    table[{to_string(r.model), to_string(r.load)}].push_back(html::number(100 * r.result.rel_error, "%+.3f %%"));
  std::vector<std::string> header = {"model", "load"};
  for (double r : study.ratios) header.push_back("R/r " + html::number(r, "%g"));
  std::vector<std::vector<std::string>> cells;
  for (const auto& [key, errors] : table) {
    std::vector<std::string> row = {key.first, key.second};
    row.insert(row.end(), errors.begin(), errors.end());
    cells.push_back(row);
  }
  std::string body =
      "<p>Static solves (CHOLMOD) of a cylinder R = 25 mm, H = 98 mm (§4.6), E = 1.25 MPa, &nu; = 0.2, t = 0.3 mm: "
      "the elongation under an axial force (tension) and the mid-height radial displacement under internal "
      "pressure with free ends, against the membrane closed forms. The paper recommends R/r between 35 and 100 "
      "for errors below 5 %.</p>\n";
  body += html::table(header, cells);
  body += html::figure(c.dir / "convergence.png", "|relative error| against R/r. Made by " + command + " (here: " +
                                                      c.invocation + ") at commit " + c.commit + ".");
  body += html::command(command);
  return body;
}

}  // namespace flexmem::report
