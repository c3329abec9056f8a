// Ensemble statistics: mean and standard error on a common strain grid from runs sampled at
// different strains, differences paired by seed, and the seed lists and sweep value lists.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "triaxial/compare_ensemble.hpp"
#include "triaxial/ensemble_statistics.hpp"
#include "triaxial/sweep_workflow.hpp"

using namespace flexmem::triaxial;

namespace {

// A shear history with q = slope * eps_a and eps_v = -slope * 1e-6 * eps_a, rows every `step` up to `last`.
EnsembleSeries linear_run(const std::string& group, std::int64_t seed, double slope, double step, double last) {
  EnsembleSeries s{group, seed, {}};
  HistoryRow consolidating;
  consolidating.stage = TriaxialStage::consolidate;
  consolidating.axial_strain = NAN;
  s.rows.push_back(consolidating);
  for (int k = 0; k * step <= last + 1e-12; ++k) {
    HistoryRow r;
    r.stage = TriaxialStage::shear;
    r.axial_strain = k * step;
    r.q = slope * r.axial_strain;
    r.volumetric_strain = -1e-6 * slope * r.axial_strain;
    r.anisotropy = 0.1;
    s.rows.push_back(r);
  }
  return s;
}

}  // namespace

TEST_CASE("ensemble statistics: mean and standard error on a common grid, paired differences", "[ensemble]") {
  // Group a: slopes 1, 2, 3 (x 1e6 Pa) sampled every 2e-3, 1e-3 and 2.5e-3; they share [0, 0.01].
  // Group b: seeds 1 and 2 only, slopes 1.5 and 2.5 (a's + 0.5).
  const std::vector<EnsembleSeries> series = {
      linear_run("a", 1, 1e6, 0.002, 0.010), linear_run("a", 2, 2e6, 0.001, 0.012), linear_run("a", 3, 3e6, 0.0025, 0.010),
      linear_run("b", 1, 1.5e6, 0.002, 0.014), linear_run("b", 2, 2.5e6, 0.002, 0.010)};
  const EnsembleTables t = ensemble_statistics(series, 0.002);
  REQUIRE(t.groups.size() == 2);
  REQUIRE(t.groups[0].label == "a");
  REQUIRE(t.groups[0].points.size() == 6);  // 0, 0.002, ..., 0.01
  for (const EnsemblePoint& p : t.groups[0].points) {
    const double e = p.axial_strain;
    CHECK(p.runs == 3);
    // Linear histories resample exactly. Mean slope 2e6; sample sd of {1, 2, 3}e6 is 1e6, so se = 1e6 e / sqrt(3).
    CHECK(p.mean[0] == Approx(2e6 * e).margin(1e-6));
    CHECK(p.standard_error[0] == Approx(1e6 * e / std::sqrt(3.0)).margin(1e-6));
    CHECK(p.mean[1] == Approx(-2.0 * e).margin(1e-15));
    CHECK(p.mean[5] == Approx(0.1));
    CHECK(p.standard_error[5] == Approx(0.0).margin(1e-15));
  }
  CHECK(t.groups[0].points.back().axial_strain == Approx(0.01));
  // b - a over the seeds both have (1, 2): each difference is 0.5e6 e, so the mean is that and the error 0.
  REQUIRE(t.differences.size() == 1);
  CHECK(t.differences[0].label == "b-a");
  for (const EnsemblePoint& p : t.differences[0].points) {
    CHECK(p.runs == 2);
    CHECK(p.mean[0] == Approx(0.5e6 * p.axial_strain).margin(1e-6));
    CHECK(p.standard_error[0] == Approx(0.0).margin(1e-6));
  }
  // One run: the standard error is undefined, written as nan.
  const EnsembleTables one = ensemble_statistics({linear_run("a", 1, 1e6, 0.002, 0.004)}, 0.002);
  CHECK(std::isnan(one.groups[0].points[1].standard_error[0]));
  CHECK(ensemble_csv(one).find(",nan") != std::string::npos);
  CHECK(ensemble_csv(t).rfind("group,axial_strain,runs,q_mean_Pa,q_se_Pa,volumetric_strain_mean,", 0) == 0);
  CHECK(ensemble_differences_csv(t).rfind("pair,axial_strain,runs,q_diff_mean_Pa,q_diff_se_Pa,", 0) == 0);
  // A seed twice in one group is an error.
  CHECK_THROWS_WITH(ensemble_statistics({linear_run("a", 1, 1, 0.002, 0.004), linear_run("a", 1, 2, 0.002, 0.004)}, 0.002),
                    Catch::Contains("seed 1 twice"));
}

TEST_CASE("seed lists: ranges and lists, errors naming the value", "[ensemble]") {
  CHECK(parse_seed_list("1-3,7") == std::vector<std::int64_t>{1, 2, 3, 7});
  CHECK(parse_seed_list("5") == std::vector<std::int64_t>{5});
  CHECK_THROWS_WITH(parse_seed_list("8-1"), Catch::Contains("--seeds 8-1: the range 8-1 runs backwards"));
  CHECK_THROWS_WITH(parse_seed_list("1-x"), Catch::Contains("'x' is not a seed"));
  CHECK_THROWS_WITH(parse_seed_list("-3"), Catch::Contains("'' is not a seed"));
  CHECK_THROWS_WITH(parse_seed_list("1,2,1"), Catch::Contains("seed 1 is given twice"));
  CHECK_THROWS_WITH(parse_seed_list("1,"), Catch::Contains("ends with ','"));
  CHECK_THROWS_WITH(parse_seed_list(""), Catch::Contains("empty"));
  CHECK_THROWS_WITH(parse_seed_list("0-100000"), Catch::Contains("100001 seeds"));
  CHECK_THROWS_WITH(parse_seed_list("99999999999999999"), Catch::Contains("outside run.seed's range"));
}

TEST_CASE("sweep value lists: commas inside arrays belong to the value; bad lists and keys are errors", "[ensemble][sweep]") {
  const SweepAxis a = parse_sweep_axis("membrane.thickness=0.3e-3,0.6e-3");
  CHECK(a.key == "membrane.thickness");
  CHECK(a.values == std::vector<std::string>{"0.3e-3", "0.6e-3"});
  CHECK(parse_sweep_axis("output.snapshot_strains=[0,0.01],[0,0.02]").values == std::vector<std::string>{"[0,0.01]", "[0,0.02]"});
  CHECK_THROWS_WITH(parse_sweep_axis("membrane.thickness="), Catch::Contains("an empty value"));
  CHECK_THROWS_WITH(parse_sweep_axis("membrane.thickness=0.3e-3,,0.6e-3"), Catch::Contains("an empty value in the list '0.3e-3,,0.6e-3'"));
  CHECK_THROWS_WITH(parse_sweep_axis("output.snapshot_strains=[0,0.01"), Catch::Contains("'[' is not closed"));
  CHECK_THROWS_WITH(parse_sweep_axis("membrane.thickness"), Catch::Contains("expected key=v1,v2"));
  CHECK_THROWS_WITH(parse_sweep_axis("run.seed=1,1"), Catch::Contains("the value 1 is given twice"));
  SweepOptions o;
  o.vary = {parse_sweep_axis("membrane.thicknes=0.3e-3,0.6e-3")};
  CHECK_THROWS_WITH(plan_sweep(o), Catch::Contains("--vary membrane.thicknes=0.3e-3,0.6e-3: --set membrane.thicknes=0.3e-3: unknown key"));
  o.vary = {parse_sweep_axis("membrane.thickness=0.3e-3,thick")};
  CHECK_THROWS_WITH(plan_sweep(o), Catch::Contains("'thick' is not a TOML value"));
  o.vary = {parse_sweep_axis("membrane.thickness=0.3e-3,0.6e-3"), parse_sweep_axis("test.boundary=rigid,fem")};
  o.seeds = {1, 2};
  const std::vector<SweepRun> runs = plan_sweep(o);
  REQUIRE(runs.size() == 8);  // 2 x 2 combinations x 2 seeds
  CHECK(runs[0].group == "membrane.thickness=0.3e-3 test.boundary=rigid");
  CHECK(runs[7].group == "membrane.thickness=0.6e-3 test.boundary=fem");
  CHECK(runs[7].seed == 2);
}
