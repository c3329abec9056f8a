// The paper's claims about flexible against rigid boundaries, each with the ensemble numbers
// behind it and a verdict: holds / does not hold when the difference is clear of twice its
// standard error, open otherwise (always open with one seed: no standard error exists). The
// numbers are the triaxial section's: the same runs read back (report/triaxial_studies.hpp), the
// same mean_and_error; differences between boundaries or cases are paired by seed, as in the
// section's difference figures.
#include <cmath>

#include "report/html.hpp"
#include "report/sections.hpp"
#include "report/triaxial_studies.hpp"

namespace flexmem::report {

namespace {

using M = triaxial::ShearMeasures;

struct Verdict {
  std::string word, css;
};
const Verdict holds{"holds", "verdict-holds"}, fails{"does not hold", "verdict-fails"}, open{"open", "verdict-open"};

// Does |d| stay below `limit` (holds), above it (fails), or straddle it within 2 SE (open)?
Verdict below(const MeanError& d, double limit) {
  if (d.n < 2 || std::isnan(d.standard_error)) return open;
  if (std::abs(d.mean) + 2 * d.standard_error < limit) return holds;
  if (std::abs(d.mean) - 2 * d.standard_error > limit) return fails;
  return open;
}

// Is d clearly positive (holds), clearly not (fails), or within 2 SE of zero (open)?
Verdict positive(const MeanError& d) {
  if (d.n < 2 || std::isnan(d.standard_error)) return open;
  if (d.mean - 2 * d.standard_error > 0) return holds;
  if (d.mean + 2 * d.standard_error < 0) return fails;
  return open;
}

std::string pm(const MeanError& m, double scale, const char* format) {
  std::string s = html::number(scale * m.mean, format);
  if (m.n < 2) return s;
  std::string se = html::number(scale * m.standard_error, format);
  if (!se.empty() && se.front() == '+') se.erase(0, 1);  // a signed format signs the mean only
  return s + " ± " + se;
}

struct Claim {
  std::string figure, claim, numbers;
  Verdict verdict;
};

}  // namespace

std::string claims_section(const SectionContext& c) {
  std::vector<Claim> claims;
  const std::vector<StudyResult> results = run_studies(paper_triaxial_studies(), c);  // read back: the triaxial section ran them
  for (const StudyResult& r : results) {
    const TriaxialStudy& s = r.study;
    if (s.name == "thickness") continue;
    const std::string cs = std::filesystem::path(s.case_files.front()).stem().string();
    const EnsembleRuns* rigid = r.find(cs, "rigid");
    const EnsembleRuns* ball = r.find(cs, "ball");
    const EnsembleRuns* fem = r.find(cs, "fem");
    if (!rigid || !ball || !fem) continue;
    // Fig. 6: "limited influence on the stress-strain behaviour": taken as peak q within 10 %.
    const MeanError qb = ball->of(&M::peak_q), qr = rigid->of(&M::peak_q), qf = fem->of(&M::peak_q);
    const MeanError rel = paired(*rigid, *ball, [](const M& a, const M& b) { return (a.peak_q - b.peak_q) / b.peak_q; });
    claims.push_back({"Fig. 6 (" + s.name + ")", "The boundary has a limited effect on q (taken as: rigid peak q within 10 % of the ball membrane's)",
                      "peak q rigid " + pm(qr, 1e-3, "%.2f") + " kPa, ball " + pm(qb, 1e-3, "%.2f") + ", FEM " +
                          pm(qf, 1e-3, "%.2f") + "; (rigid - ball) / ball, paired by seed = " + pm(rel, 100, "%+.1f") + " %",
                      below(rel, 0.10)});
    // Fig. 7: flexible boundary volumetric strain about twice the rigid one (both contractive).
    const MeanError vb = ball->of(&M::final_volumetric_strain), vr = rigid->of(&M::final_volumetric_strain);
    const MeanError ratio = paired(*ball, *rigid, [](const M& a, const M& b) {
      return a.final_volumetric_strain / b.final_volumetric_strain;
    });
    Verdict v7 = open;
    if (ratio.n >= 2 && std::isfinite(ratio.standard_error) && vr.mean > 0 && vb.mean > 0) {
      const double off = std::abs(ratio.mean - 2.0);  // the claim: 1.5 <= ratio <= 2.5
      v7 = off + 2 * ratio.standard_error < 0.5 ? holds : off - 2 * ratio.standard_error > 0.5 ? fails : open;
    }
    claims.push_back({"Fig. 7 (" + s.name + ")", "Volumetric strain under the flexible membrane is about twice the rigid wall's (1.5-2.5x, contractive)",
                      "final eps_v ball " + pm(vb, 100, "%.3f") + " %, rigid " + pm(vr, 100, "%.3f") + " %; ball / rigid, paired by seed = " +
                          pm(ratio, 1, "%.2f"),
                      v7});
    // Fig. 8: flexible specimens barrel.
    const MeanError bb = ball->of(&M::max_barrelling);
    claims.push_back({"Fig. 8 (" + s.name + ")", "The flexible-membrane specimen barrels (max barrelling above 1 %)",
                      "max barrelling ball " + pm(bb, 100, "%.2f") + " %, FEM " + pm(fem->of(&M::max_barrelling), 100, "%.2f") + " %",
                      positive({bb.mean - 0.01, bb.standard_error, bb.n})});
    // Fig. 13: the boundary changes the fabric evolution.
    const MeanError ab = ball->of(&M::max_anisotropy), ar = rigid->of(&M::max_anisotropy);
    const MeanError da = paired(*ball, *rigid, [](const M& a, const M& b) { return a.max_anisotropy - b.max_anisotropy; });
    claims.push_back({"Fig. 13 (" + s.name + ")", "The boundary changes the fabric anisotropy (max a differs, ball vs rigid)",
                      "max a ball " + pm(ab, 1, "%.3f") + ", rigid " + pm(ar, 1, "%.3f") + ", difference paired by seed " + pm(da, 1, "%+.3f"),
                      positive({std::abs(da.mean), da.standard_error, da.n})});
  }
  claims.push_back({"Fig. 10", "The boundary changes the distribution of contact forces",
                    "not reduced to one number here: see the normal-force PDF overlays of the triaxial section", open});
  for (const StudyResult& r : results) {
    if (r.study.name != "thickness") continue;
    std::string numbers;
    for (const EnsembleRuns& e : r.ensembles)
      numbers += (numbers.empty() ? "" : ", ") + e.case_name + " " + pm(e.of(&M::peak_q), 1e-3, "%.2f") + " kPa";
    Verdict v = holds;
    for (std::size_t k = 1; k < r.ensembles.size(); ++k) {
      const MeanError rise = paired(r.ensembles[k], r.ensembles[k - 1], [](const M& a, const M& b) { return a.peak_q - b.peak_q; });
      numbers += "; " + r.ensembles[k].case_name + " - " + r.ensembles[k - 1].case_name + " " + pm(rise, 1e-3, "%+.2f") + " kPa";
      const Verdict step = positive(rise);
      if (step.word == fails.word) v = fails;
      else if (step.word == open.word && v.word != fails.word) v = open;
    }
    claims.push_back({"Fig. 14", "A thicker membrane gives a larger q (peak q rises from M1 to M3)", "peak q " + numbers + " (paired by seed)", v});
  }

  std::string body = "<p>Verdicts: <b>holds</b> or <b>does not hold</b> when the ensemble difference is clear of "
                     "the threshold by twice its standard error; <b>open</b> otherwise, and always with a single seed.</p>\n"
                     "<table>\n<tr><th>figure</th><th class=\"text\">claim</th><th class=\"text\">numbers (mean ± standard error)</th>"
                     "<th>verdict</th></tr>\n";
  for (const Claim& k : claims)
    body += "<tr><td>" + html::escape(k.figure) + "</td><td class=\"text\">" + html::escape(k.claim) + "</td><td class=\"text\">" + html::escape(k.numbers) +
            "</td><td class=\"" + k.verdict.css + "\">" + k.verdict.word + "</td></tr>\n";
  body += "</table>\n<p>From the runs of the triaxial section; made by <code>" + html::escape(c.invocation) +
          "</code> at commit " + html::escape(c.commit) + ".</p>\n";
  return body;
}

}  // namespace flexmem::report
