// `flexmem report --quick`: the whole pipeline end to end (minutes in Release; skipped under the
// sanitizers, where the same code paths run in the triaxial and verification tests), then a
// second call that reuses every section.
#include <catch2/catch.hpp>
#include <filesystem>

#include "tests/support/files.hpp"
#include "tests/support/run_flexmem.hpp"

using flexmem::testing::run_flexmem;
using flexmem::testing::slurp;

TEST_CASE("report rejects a negative seed naming it") {
  const auto dir = flexmem::testing::fresh_dir("report-bad-seed");
  const auto r = run_flexmem("report --quick --seeds 1,-3 --out " + (dir / "r").string());
  CHECK(r.code == 1);
  CHECK(r.output.find("-3") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "r" / "index.html"));
}

TEST_CASE("report --quick writes one self-contained page and resumes without rerunning") {
#ifdef FLEXMEM_SANITIZED_BUILD
  SUCCEED("skipped in the sanitizer build (minutes long; its parts are tested on their own)");
#else
  const auto dir = flexmem::testing::fresh_dir("report-quick");
  const std::string out = (dir / "report").string();
  const auto first = run_flexmem("report --quick -q --out " + out);
  INFO(first.output);
  REQUIRE(first.code == 0);
  const std::string page = slurp(dir / "report" / "index.html");
  for (const char* id : {"stiffness", "radius-ratio", "clamped-pressure", "triaxial", "claims"})
    CHECK(page.find(std::string("<section id=\"") + id + "\">") != std::string::npos);
  // Figures are embedded, not linked: the page opens on its own.
  std::size_t images = 0;
  for (auto p = page.find("data:image/png;base64,"); p != std::string::npos; p = page.find("data:image/png;base64,", p + 1)) ++images;
  CHECK(images >= 10);
  CHECK(page.find("figure missing") == std::string::npos);
  CHECK(page.find("commit") != std::string::npos);
  // Table 3 as printed: Kn of M2 is 541.27 N/m (Eq. 25 with t = 0.6 mm).
  CHECK(page.find("541.27") != std::string::npos);

  const auto second = run_flexmem("report --quick -q --out " + out);
  REQUIRE(second.code == 0);
  std::size_t reused = 0;
  for (auto p = second.output.find(": reused "); p != std::string::npos; p = second.output.find(": reused ", p + 1)) ++reused;
  CHECK(reused == 5);
#endif
}
