// `flexmem report --quick`: the whole pipeline end to end (minutes in Release; skipped under the
// sanitizers, where the same code paths run in the triaxial, verification and report tests),
// the triaxial chapter's numbers checked against the runs' own histories, then calls that reuse
// every section, and every finished run when two sections must be rebuilt. The two-seed
// statistics of the chapter are checked on a tiny case in tests/report.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include "tests/support/csv_table.hpp"
#include "tests/support/files.hpp"
#include "tests/support/html_cells.hpp"
#include "tests/support/run_flexmem.hpp"

using flexmem::testing::history_value_at;
using flexmem::testing::read_csv;
using flexmem::testing::run_flexmem;
using flexmem::testing::slurp;

TEST_CASE("report rejects a negative seed, a seed given twice and a bad job count, naming them") {
  const auto dir = flexmem::testing::fresh_dir("report-bad-seed");
  for (const auto& [options, message] : std::vector<std::pair<std::string, std::string>>{
           {"--seeds 1,-3", "-3"}, {"--seeds 2,2", "seed 2 is given twice"}, {"--jobs 0", "--jobs: 0"}}) {
    const auto r = run_flexmem("report --quick " + options + " --out " + (dir / "r").string());
    CHECK(r.code == 1);
    CHECK(r.output.find(message) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "r" / "index.html"));
  }
}

TEST_CASE("report --quick writes one self-contained page from the seed ensembles and resumes without rerunning") {
#ifdef FLEXMEM_SANITIZED_BUILD
  SUCCEED("skipped in the sanitizer build (minutes long; its parts are tested on their own)");
#else
  const auto dir = flexmem::testing::fresh_dir("report-quick");
  const auto out = dir / "report";
  const std::string command = "report --quick -q --out " + out.string();
  const auto first = run_flexmem(command);
  INFO(first.output);
  REQUIRE(first.code == 0);
  const std::string page = slurp(out / "index.html");
  for (const char* id : {"stiffness", "radius-ratio", "clamped-pressure", "triaxial", "claims"})
    CHECK(page.find(std::string("<section id=\"") + id + "\">") != std::string::npos);
  // Figures are embedded, not linked: the page opens on its own.
  std::size_t images = 0;
  for (auto p = page.find("data:image/png;base64,"); p != std::string::npos; p = page.find("data:image/png;base64,", p + 1)) ++images;
  CHECK(images >= 10);
  CHECK(page.find("figure missing") == std::string::npos);
  CHECK(page.find("commit") != std::string::npos);
  CHECK(page.find("flexmem compare cases/T1-ball.toml --quick --boundaries rigid,ball,fem --seeds 1") != std::string::npos);
  // Table 3 as printed: Kn of M2 is 541.27 N/m (Eq. 25 with t = 0.6 mm).
  CHECK(page.find("541.27") != std::string::npos);

  // One seed: the curves of T1 and of the thickness series are that seed's runs, read back here
  // from their history.csv, with no standard error.
  const auto t1 = out / "triaxial" / "T1";
  const auto thickness = out / "triaxial" / "thickness";
  const auto run_dir = [&](const std::filesystem::path& study, const std::string& group) {
    return study == t1 ? t1 / "T1-ball" / "seed-1" / group : thickness / group / "seed-1" / "ball";
  };
  for (const auto& study : {t1, thickness}) {
    std::map<std::string, int> rows_per_group;
    for (auto& row : read_csv(study / "ensemble.csv")) {
      const double e = std::stod(row["axial_strain"]);
      CHECK(row["runs"] == "1");
      for (const auto& [column, mean, se] : {std::tuple{"q_Pa", "q_mean_Pa", "q_se_Pa"},
                                             std::tuple{"volumetric_strain", "volumetric_strain_mean", "volumetric_strain_se"}}) {
        const double a = history_value_at(run_dir(study, row["group"]), column, e);
        CHECK(std::stod(row[mean]) == Approx(a).margin(1e-8 * std::abs(a) + 1e-12));
        CHECK(row[se] == "nan");
      }
      ++rows_per_group[row["group"]];
    }
    CHECK(rows_per_group.size() == 3);  // rigid, ball, fem / M1, M2, M3
    for (const auto& [g, n] : rows_per_group) CHECK(n >= 5);
  }
  // The page's q table of T1 at its last strain column, and the claims' rigid peak q of T1.
  const auto q_table = page.find("Deviator stress q (kPa) at a few axial strains", page.find("<h3>T1</h3>"));
  REQUIRE(q_table != std::string::npos);
  const std::string last = flexmem::testing::html_last_strain_header(page, q_table);
  double e_last = NAN;
  for (auto& row : read_csv(t1 / "ensemble.csv")) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", 100 * std::stod(row["axial_strain"]));
    if (row["group"] == "fem" && last == text) e_last = std::stod(row["axial_strain"]);
  }
  REQUIRE(std::isfinite(e_last));
  for (const char* b : {"rigid", "ball", "fem"}) {
    const auto cells = flexmem::testing::html_row_cells(page, q_table, b);
    REQUIRE(cells.size() >= 3);
    INFO(b << " at " << e_last << ": " << cells.back());
    CHECK(flexmem::testing::mean_plus_minus(cells.back()).first == Approx(1e-3 * history_value_at(run_dir(t1, b), "q_Pa", e_last)).margin(0.006));
  }
  const auto fig6 = page.find("peak q rigid ", page.find("<section id=\"claims\">"));
  REQUIRE(fig6 != std::string::npos);
  CHECK(std::stod(page.substr(fig6 + 13)) == Approx(1e-3 * flexmem::testing::history_max(run_dir(t1, "rigid"), "q_Pa")).margin(0.006));

  // Again: every section is reused.
  const auto second = run_flexmem(command);
  REQUIRE(second.code == 0);
  std::size_t reused = 0;
  for (auto p = second.output.find(": reused "); p != std::string::npos; p = second.output.find(": reused ", p + 1)) ++reused;
  CHECK(reused == 5);

  // As if stopped inside the triaxial section: its fragment, the claims' and one boundary's run
  // are gone. The next call reruns that run only (from its consolidated specimen) and rebuilds
  // the two sections.
  const auto kept = run_dir(t1, "ball") / "checkpoint.h5";
  const auto stamp = std::filesystem::last_write_time(kept);
  std::filesystem::remove(out / "triaxial" / "section.html");
  std::filesystem::remove(out / "claims" / "section.html");
  std::filesystem::remove_all(out / "triaxial" / "T2" / "T2-ball" / "seed-1" / "rigid");
  const auto third = run_flexmem(command);
  INFO(third.output);
  REQUIRE(third.code == 0);
  CHECK(std::filesystem::last_write_time(kept) == stamp);
  CHECK(std::filesystem::exists(out / "triaxial" / "T2" / "T2-ball" / "seed-1" / "rigid" / "history.csv"));
  CHECK(slurp(out / "index.html").find("<h3>thickness</h3>") != std::string::npos);
#endif
}
