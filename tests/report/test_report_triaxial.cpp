// The report's triaxial chapter on a tiny case with two seeds run as compare --seeds runs them:
// its band data, its tables and the measures behind the claims are the two runs' own
// histories, read back here: mean (a + b) / 2 and standard error |a - b| / 2 (sample standard
// deviation |a - b| / sqrt 2 over sqrt 2); a second call runs nothing.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include "report/report.hpp"
#include "report/triaxial_studies.hpp"
#include "tests/support/csv_table.hpp"
#include "tests/support/files.hpp"
#include "tests/support/html_cells.hpp"
#include "tests/support/tiny_case.hpp"

using namespace flexmem::report;
using flexmem::testing::history_value_at;
using flexmem::testing::read_csv;

TEST_CASE("report triaxial chapter: two seeds give the bands, tables and paired measures of the runs' histories", "[report]") {
  const auto root = flexmem::testing::fresh_dir("report-triaxial-two-seeds");
  const auto file = flexmem::testing::write_tiny_case_file(root, "rigid", 0.006);  // tiny.toml, a few rows
  const auto out = root / "report";
  ReportOptions o;
  o.out_dir = out;
  o.seeds = {1, 2};
  o.jobs = 2;
  o.threads = 1;
  o.quiet = true;
  o.executable = FLEXMEM_BINARY;
  std::filesystem::create_directories(out / "triaxial");
  const SectionContext c{out / "triaxial", out, o, "commit-under-test", "flexmem report --seeds 1,2 --jobs 2"};
  const TriaxialStudy study{"tiny-study", {file.string()}, {"rigid", "ball"}};
  const std::vector<StudyResult> results = run_studies({study}, c);
  REQUIRE(results.size() == 1);
  const StudyResult& r = results.front();
  const auto run = [&](const std::string& boundary, int seed) {
    return out / "triaxial" / "tiny-study" / "tiny" / ("seed-" + std::to_string(seed)) / boundary;
  };
  const std::string html = triaxial_study_html(r, c);

  // The band data (the figures' ensemble.csv) at every grid strain.
  int rows = 0;
  for (auto& row : read_csv(r.dir / "ensemble.csv")) {
    const std::string b = row["group"];
    const double e = std::stod(row["axial_strain"]);
    CHECK(row["runs"] == "2");
    for (const auto& [column, mean, se] : {std::tuple{"q_Pa", "q_mean_Pa", "q_se_Pa"},
                                           std::tuple{"volumetric_strain", "volumetric_strain_mean", "volumetric_strain_se"}}) {
      const double a = history_value_at(run(b, 1), column, e), z = history_value_at(run(b, 2), column, e);
      INFO(b << " " << column << " at " << e);
      const double rounding = 1e-8 * (std::abs(a) + std::abs(z)) + 1e-12;  // history.csv: 10 digits, ensemble.csv: 9
      CHECK(std::stod(row[mean]) == Approx(0.5 * (a + z)).margin(rounding));
      CHECK(std::stod(row[se]) == Approx(0.5 * std::abs(a - z)).margin(rounding));
    }
    ++rows;
  }
  CHECK(rows >= 2 * 3);  // both boundaries, 0 to 0.6 % in steps of 0.2 %

  // The q table's last column, as printed (kPa, two decimals).
  const auto q_table = html.find("Deviator stress q (kPa) at a few axial strains");
  REQUIRE(q_table != std::string::npos);
  const std::string last = flexmem::testing::html_last_strain_header(html, q_table);
  double e_last = NAN;
  for (auto& row : read_csv(r.dir / "ensemble.csv")) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", 100 * std::stod(row["axial_strain"]));
    if (row["group"] == "ball" && last == text) e_last = std::stod(row["axial_strain"]);
  }
  REQUIRE(std::isfinite(e_last));
  for (const char* b : {"rigid", "ball"}) {
    const auto cells = flexmem::testing::html_row_cells(html, q_table, b);
    REQUIRE(cells.size() >= 3);
    CHECK(cells[1] == "2");
    const auto [mean, se] = flexmem::testing::mean_plus_minus(cells.back());
    const double qa = history_value_at(run(b, 1), "q_Pa", e_last), qz = history_value_at(run(b, 2), "q_Pa", e_last);
    INFO(b << " at " << e_last << ": " << cells.back());
    CHECK(mean == Approx(0.5e-3 * (qa + qz)).margin(0.006));
    CHECK(se == Approx(0.5e-3 * std::abs(qa - qz)).margin(0.006));
  }

  // The measures behind the claims: peak q per boundary and its difference paired by seed.
  const EnsembleRuns* rigid = r.find("tiny", "rigid");
  const EnsembleRuns* ball = r.find("tiny", "ball");
  REQUIRE(rigid);
  REQUIRE(ball);
  const double pr1 = flexmem::testing::history_max(run("rigid", 1), "q_Pa"), pr2 = flexmem::testing::history_max(run("rigid", 2), "q_Pa");
  const double pb1 = flexmem::testing::history_max(run("ball", 1), "q_Pa"), pb2 = flexmem::testing::history_max(run("ball", 2), "q_Pa");
  const MeanError peak = rigid->of(&flexmem::triaxial::ShearMeasures::peak_q);
  CHECK(peak.n == 2);
  CHECK(peak.mean == Approx(0.5 * (pr1 + pr2)).epsilon(1e-8));
  // history.csv prints q to 10 significant digits (5e-6 Pa at ~50 kPa): a half difference of two values read
  // back is good to 5e-6 Pa.
  const double printed = 1e-5;
  CHECK(peak.standard_error == Approx(0.5 * std::abs(pr1 - pr2)).epsilon(1e-8).margin(printed));
  const MeanError d = paired(*ball, *rigid, [](const auto& a, const auto& b) { return a.peak_q - b.peak_q; });
  CHECK(d.mean == Approx(0.5 * ((pb1 - pr1) + (pb2 - pr2))).epsilon(1e-8).margin(printed));
  CHECK(d.standard_error == Approx(0.5 * std::abs((pb1 - pr1) - (pb2 - pr2))).epsilon(1e-8).margin(printed));

  // Every figure is there and names the command and the commit.
  CHECK(html.find("figure missing") == std::string::npos);
  std::size_t figures = 0, named = 0;
  for (auto p = html.find("<figcaption>"); p != std::string::npos; p = html.find("<figcaption>", p + 1)) {
    ++figures;
    const std::string caption = html.substr(p, html.find("</figcaption>", p) - p);
    if (caption.find("flexmem report --seeds 1,2 --jobs 2") != std::string::npos && caption.find("commit-under-test") != std::string::npos) ++named;
  }
  CHECK(figures >= 5);
  CHECK(named == figures);
  CHECK(html.find("bands: ±1 standard error") != std::string::npos);

  // Asked again (as the claims section does), nothing runs: the checkpoints stay as they were.
  const auto stamp = std::filesystem::last_write_time(run("ball", 2) / "checkpoint.h5");
  const auto again = run_studies({study}, c);
  CHECK(std::filesystem::last_write_time(run("ball", 2) / "checkpoint.h5") == stamp);
  CHECK(again.front().ensembles.size() == 2);
  std::filesystem::remove_all(root);
}
