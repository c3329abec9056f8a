// Figs. 6-14: the paper's triaxial cases with each boundary on the same consolidated specimens, as
// seed ensembles: mean ± standard error of the measures and of q and eps_v at a few strains, and
// figures with ±1 standard-error bands per boundary, all from the study's ensemble statistics.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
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

std::size_t quantity_index(const std::string& name) {
  const auto& q = triaxial::ensemble_quantities();
  for (std::size_t k = 0; k < q.size(); ++k)
    if (q[k].name == name) return k;
  throw Error("report: no ensemble quantity " + name);
}

// Grid points nearest to 1, 2, 5, 10 and 16 % axial strain within the grid, and its last point.
std::vector<std::size_t> table_points(const triaxial::EnsembleCurve& curve) {
  std::vector<std::size_t> picked;
  const auto& p = curve.points;
  if (p.empty()) return picked;
  for (double target : {0.01, 0.02, 0.05, 0.10, 0.16}) {
    if (target > p.back().axial_strain) break;
    std::size_t best = 0;
    for (std::size_t k = 1; k < p.size(); ++k)
      if (std::abs(p[k].axial_strain - target) < std::abs(p[best].axial_strain - target)) best = k;
    if (std::find(picked.begin(), picked.end(), best) == picked.end()) picked.push_back(best);
  }
  if (std::find(picked.begin(), picked.end(), p.size() - 1) == picked.end()) picked.push_back(p.size() - 1);
  return picked;
}

// One quantity of the study's curves at the table strains: a row per group, mean ± standard error.
std::string strain_table(const StudyResult& r, const std::string& first_column, const std::string& quantity, double scale,
                         const char* format) {
  if (r.tables.groups.empty()) return "";
  const std::size_t q = quantity_index(quantity);
  const std::vector<std::size_t> points = table_points(r.tables.groups.front());
  std::vector<std::string> header = {first_column, "seeds"};
  for (std::size_t k : points) header.push_back("eps_a = " + html::number(100 * r.tables.groups.front().points[k].axial_strain, "%.1f") + " %");
  std::vector<std::vector<std::string>> rows;
  for (const triaxial::EnsembleCurve& g : r.tables.groups) {
    std::vector<std::string> row = {g.label, std::to_string(g.points.front().runs)};
    for (std::size_t k : points) {
      const triaxial::EnsemblePoint& p = g.points[k];
      row.push_back(with_error({p.mean[q], p.standard_error[q], static_cast<std::size_t>(p.runs)}, scale, format));
    }
    rows.push_back(std::move(row));
  }
  return html::table(header, rows);
}

}  // namespace

std::string triaxial_study_html(const StudyResult& r, const SectionContext& c) {
  using M = triaxial::ShearMeasures;
  const bool several_cases = r.study.case_files.size() > 1;
  const std::string group_column = several_cases ? "case" : "boundary";
  std::vector<std::vector<std::string>> rows;
  for (const EnsembleRuns& e : r.ensembles) {
    rows.push_back({e.case_name, e.boundary, std::to_string(e.measures.size()),
                    with_error(e.of(&M::peak_q), 1e-3, "%.2f"), with_error(e.of(&M::axial_strain_at_peak), 100, "%.2f"),
                    with_error(e.of(&M::final_q), 1e-3, "%.2f"), with_error(e.of(&M::final_volumetric_strain), 100, "%.3f"),
                    with_error(e.of(&M::max_barrelling), 100, "%.2f"), with_error(e.of(&M::max_anisotropy), 1, "%.3f"),
                    with_error(e.of(&M::final_axial_strain), 100, "%.1f")});
  }
  std::string body = "<h3>" + html::escape(r.study.name) + "</h3>\n";
  body += html::table({"case", "boundary", "seeds", "peak q (kPa)", "eps_a at peak (%)", "final q (kPa)",
                       "final eps_v (%)", "max barrelling (%)", "max anisotropy a", "final eps_a (%)"},
                      rows);
  body += "<p>Deviator stress q (kPa) at a few axial strains, mean ± standard error over the seeds (the data of the "
          "band figures below, DIR/triaxial/" + html::escape(r.study.name) + "/ensemble.csv):</p>\n";
  body += strain_table(r, group_column, "q", 1e-3, "%.2f");
  body += "<p>Volumetric strain eps_v (%, Eq. 31 on the Eq. 28 volume, compression +) at the same strains:</p>\n";
  body += strain_table(r, group_column, "volumetric_strain", 100, "%.3f");

  // The study's statistics and band figures (what `flexmem ensemble` writes), then overlays of
  // the first seed for the two figures that are not curves against strain.
  io::write_file_atomically(r.dir / "ensemble_runs.csv", triaxial::ensemble_runs_csv(r.members));
  const std::string note = triaxial::write_ensemble_tables(r.tables, r.dir, true, r.study.name + (c.options.quick ? " (quick)" : ""));
  if (note.find("written") == std::string::npos) body += "<p class=\"missing\">" + html::escape(note) + "</p>\n";
  const std::filesystem::path overlay_dir = r.dir / "first-seed";
  std::vector<std::string> args = {"--overlay"};
  for (const EnsembleRuns& e : r.ensembles) {
    for (const triaxial::EnsembleMember& m : r.members) {
      if (m.group == e.label && m.seed == e.seeds.front()) {
        args.push_back(m.run_dir.string());
        break;
      }
    }
  }
  args.push_back("--out");
  args.push_back(overlay_dir.string());
  try {
    std::filesystem::create_directories(overlay_dir);
    io::run_plot_script("plot_triaxial.py", args);
  } catch (const Error& e) {
    body += "<p class=\"missing\">" + html::escape(e.what()) + "</p>\n";
  }

  const std::size_t seeds = c.options.seeds.size();
  const std::string bands = seeds >= 2 ? "Lines: mean over " + std::to_string(seeds) + " seeds; bands: ±1 standard error."
                                       : "One seed: the line is that run, no standard error (no band).";
  const std::string made = " Made by " + c.invocation + " at commit " + c.commit + ".";
  const std::string per = several_cases ? " per case" : " per boundary";
  body += html::figure(r.dir / "ensemble_q.png", "Deviator stress q against axial strain" + per + " (Figs. 6, 14). " + bands + made);
  body += html::figure(r.dir / "ensemble_volumetric_strain.png",
                       "Volumetric strain against axial strain" + per + " (Eq. 31, Eq. 28 volume; Fig. 7). " + bands + made);
  body += html::figure(r.dir / "ensemble_anisotropy_a.png", "Fabric anisotropy a (Eq. 42, Fig. 13)" + per + ". " + bands + made);
  if (!r.tables.differences.empty())
    body += html::figure(r.dir / "ensemble_differences.png",
                         "Differences between " + std::string(several_cases ? "cases" : "boundaries") +
                             ", paired by seed (same consolidated specimen), mean ± 1 standard error." + made,
                         true);
  const std::string first = " First seed (" + std::to_string(c.options.seeds.front()) + ")." + made;
  body += html::figure(overlay_dir / "overlay_force_pdf.png", "Normal contact force PDF at the last snapshot (Fig. 10)." + first);
  if (r.study.boundaries.size() > 1 || r.study.boundaries.front() != "rigid")
    body += html::figure(overlay_dir / "overlay_membrane_profile.png", "Membrane profile at the last snapshot (barrelling, Fig. 8)." + first);
  std::string commands;
  for (const std::string& f : r.study.case_files) commands += compare_command(r.study, f, c) + "\n";
  commands += "flexmem ensemble " + (r.dir / "ensemble_runs.csv").string() + " --out " + r.dir.string() +
              "   # the study's statistics and band figures";
  body += html::command(commands);
  return body;
}

std::string triaxial_section(const SectionContext& c) {
  std::string seeds;
  for (auto s : c.options.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  std::string body = "<p>Each case is consolidated once per seed; every boundary continues from that specimen. Values "
                     "are mean ± standard error over seeds " + html::escape(seeds) +
                     " (no error with one seed: a single specimen cannot separate the boundary from the packing). "
                     "The runs are the seed ensembles of <code>flexmem compare --seeds</code>, one process per case and "
                     "seed, " + std::to_string(c.options.jobs) + " at a time. ";
  body += c.options.quick ? "Quick sizes: ~150 particles to at most 3 % axial strain; the numbers check the pipeline, "
                            "they do not decide the paper's questions.</p>\n"
                          : "Paper-size specimens (cases/*.toml).</p>\n";
  for (const StudyResult& r : run_studies(paper_triaxial_studies(), c)) body += triaxial_study_html(r, c);
  return body;
}

}  // namespace flexmem::report
