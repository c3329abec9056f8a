// The report's own pieces: embedded figures (RFC 4648 base64 test vectors), the ensemble
// statistics (hand-computed), and the sections' order and ids.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <set>

#include "report/html.hpp"
#include "report/report.hpp"
#include "report/triaxial_studies.hpp"
#include "tests/support/files.hpp"

using namespace flexmem::report;

namespace {

std::string embedded_payload(const std::string& bytes) {
  const auto dir = flexmem::testing::fresh_dir("report-figure");
  std::filesystem::create_directories(dir);
  const auto png = dir / "x.png";
  std::ofstream(png, std::ios::binary) << bytes;
  const std::string html = html::figure(png, "caption");
  const std::string tag = "base64,";
  const auto at = html.find(tag);
  REQUIRE(at != std::string::npos);
  const auto start = at + tag.size();
  return html.substr(start, html.find('"', start) - start);
}

}  // namespace

TEST_CASE("report figures are embedded as RFC 4648 base64") {
  // RFC 4648 section 10 test vectors.
  CHECK(embedded_payload("f") == "Zg==");
  CHECK(embedded_payload("fo") == "Zm8=");
  CHECK(embedded_payload("foo") == "Zm9v");
  CHECK(embedded_payload("foob") == "Zm9vYg==");
  CHECK(embedded_payload("fooba") == "Zm9vYmE=");
  CHECK(embedded_payload("foobar") == "Zm9vYmFy");
}

TEST_CASE("a missing report figure is shown as missing, not dropped") {
  const std::string s = html::figure("/nonexistent/figure.png", "q against eps_a");
  CHECK(s.find("figure missing") != std::string::npos);
  CHECK(s.find("/nonexistent/figure.png") != std::string::npos);
}

TEST_CASE("report tables escape their cells") {
  const std::string t = html::table({"a<b"}, {{"x & y"}});
  CHECK(t.find("a&lt;b") != std::string::npos);
  CHECK(t.find("x &amp; y") != std::string::npos);
}

TEST_CASE("ensemble mean and standard error") {
  // {1, 2, 3, 4}: mean 2.5, sample variance 5/3, standard error sqrt(5/3 / 4) = 0.6454972.
  const MeanError m = mean_and_error({1.0, 2.0, 3.0, 4.0});
  CHECK(m.n == 4);
  CHECK(m.mean == Approx(2.5));
  CHECK(m.standard_error == Approx(std::sqrt(5.0 / 12.0)));
  const MeanError one = mean_and_error({7.0});
  CHECK(one.mean == Approx(7.0));
  CHECK(std::isnan(one.standard_error));  // one seed has no standard error
}

TEST_CASE("report sections have distinct ids in page order") {
  std::set<std::string> ids;
  for (const ReportSection& s : report_sections()) CHECK(ids.insert(s.id).second);
  REQUIRE(report_sections().front().id == "stiffness");
  REQUIRE(report_sections().back().id == "claims");  // the claims read the triaxial runs
}
