// Figs. 6-14: the paper's triaxial cases with each boundary on the same consolidated specimens,
// as ensemble tables (mean ± standard error over the seeds) and overlay figures of the first seed.
#include <cmath>

#include "core/error.hpp"
#include "io/plot_script.hpp"
#include "report/html.hpp"
#include "report/sections.hpp"
#include "report/triaxial_studies.hpp"

namespace flexmem::report {

namespace {

std::string with_error(const MeanError& m, double scale, const char* format) {
  std::string s = html::number(scale * m.mean, format);
  if (m.n >= 2) s += " ± " + html::number(scale * m.standard_error, format);
  return s;
}

std::string study_html(const StudyResult& r, const SectionContext& c) {
  using M = triaxial::ShearMeasures;
  std::vector<std::vector<std::string>> rows;
  for (const EnsembleRuns& e : r.ensembles) {
    rows.push_back({e.case_name, e.boundary, std::to_string(e.runs.size()),
                    with_error(e.of(&M::peak_q), 1e-3, "%.2f"), with_error(e.of(&M::axial_strain_at_peak), 100, "%.2f"),
                    with_error(e.of(&M::final_q), 1e-3, "%.2f"), with_error(e.of(&M::final_volumetric_strain), 100, "%.3f"),
                    with_error(e.of(&M::max_barrelling), 100, "%.2f"), with_error(e.of(&M::max_anisotropy), 1, "%.3f"),
                    html::number(100 * e.runs.front().measures.final_axial_strain, "%.1f")});
  }
  std::string body = "<h3>" + html::escape(r.study.name) + "</h3>\n";
  body += html::table({"case", "boundary", "seeds", "peak q (kPa)", "eps_a at peak (%)", "final q (kPa)",
                       "final eps_v (%)", "max barrelling (%)", "max anisotropy a", "final eps_a (%)"},
                      rows);
  // Overlays of the first seed's runs (scripts/plot_triaxial.py --overlay).
  const std::filesystem::path fig_dir = c.dir / r.study.name;
  std::vector<std::string> args = {"--overlay"};
  for (const auto& d : r.first_seed_dirs) args.push_back(d.string());
  args.push_back("--out");
  args.push_back(fig_dir.string());
  try {
    std::filesystem::create_directories(fig_dir);
    io::run_plot_script("plot_triaxial.py", args);
  } catch (const Error& e) {
    body += "<p class=\"missing\">" + html::escape(e.what()) + "</p>\n";
  }
  std::string cases;
  for (const auto& f : r.study.case_files) cases += " " + f;
  std::string boundaries;
  for (const auto& b : r.study.boundaries) boundaries += (boundaries.empty() ? "" : ",") + b;
  const std::string command = "for each case and seed: flexmem compare" + std::string(c.options.quick ? " --quick" : "") +
                              " CASE --boundaries " + boundaries + " (run.seed = the seed); cases:" + cases;
  const std::string made = " First seed. Made by " + c.invocation + " at commit " + c.commit + ".";
  body += html::figure(fig_dir / "overlay_q.png", "Deviator stress q against axial strain (Figs. 6, 14)." + made);
  body += html::figure(fig_dir / "overlay_volumetric_strain.png", "Volumetric strain (Eq. 31, Eq. 28 volume; Fig. 7)." + made);
  body += html::figure(fig_dir / "overlay_anisotropy.png", "Fabric anisotropy a (Eq. 42, Fig. 13)." + made);
  body += html::figure(fig_dir / "overlay_force_pdf.png", "Normal contact force PDF at the last snapshot (Fig. 10)." + made);
  if (r.study.boundaries.size() > 1 || r.study.boundaries.front() != "rigid")
    body += html::figure(fig_dir / "overlay_membrane_profile.png", "Membrane profile at the last snapshot (barrelling, Fig. 8)." + made);
  body += html::command(command);
  return body;
}

}  // namespace

std::string triaxial_section(const SectionContext& c) {
  std::string seeds;
  for (auto s : c.options.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  std::string body = "<p>Each case is consolidated once per seed; every boundary continues from that specimen. Values "
                     "are mean ± standard error over seeds " + html::escape(seeds) +
                     " (no error with one seed: a single specimen cannot separate the boundary from the packing). ";
  body += c.options.quick ? "Quick sizes: ~150 particles to at most 3 % axial strain; the numbers check the pipeline, "
                            "they do not decide the paper's questions.</p>\n"
                          : "Paper-size specimens (cases/*.toml).</p>\n";
  for (const TriaxialStudy& s : paper_triaxial_studies()) body += study_html(run_study(s, c), c);
  return body;
}

}  // namespace flexmem::report
