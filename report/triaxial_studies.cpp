#include "report/triaxial_studies.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "io/plot_script.hpp"
#include "triaxial/case.hpp"

namespace flexmem::report {

std::vector<TriaxialStudy> paper_triaxial_studies() {
  return {
      {"T1", {"cases/T1-ball.toml"}, {"rigid", "ball", "fem"}},
      {"T2", {"cases/T2-ball.toml"}, {"rigid", "ball", "fem"}},
      {"thickness", {"cases/M1.toml", "cases/M2.toml", "cases/M3.toml"}, {"ball"}},
  };
}

MeanError EnsembleRuns::of(double triaxial::ShearMeasures::* measure) const {
  std::vector<double> values;
  for (const auto& r : runs) values.push_back(r.measures.*measure);
  return mean_and_error(values);
}

const EnsembleRuns* StudyResult::find(const std::string& case_name, const std::string& boundary) const {
  for (const EnsembleRuns& e : ensembles)
    if (e.case_name == case_name && e.boundary == boundary) return &e;
  return nullptr;
}

StudyResult run_study(const TriaxialStudy& study, const SectionContext& c) {
  StudyResult result;
  result.study = study;
  for (const std::string& file : study.case_files) {
    const std::filesystem::path path = io::find_project_file(file);
    if (path.empty()) throw Error("report: case file " + file + " not found (run from the source tree)");
    triaxial::TriaxialCase base = triaxial::read_triaxial_case(path);
    if (c.options.quick) base = triaxial::quick_variant(base);
    base.run.threads = c.options.threads;
    const std::string case_name = std::filesystem::path(file).stem().string();
    std::vector<EnsembleRuns> per_boundary;
    for (const std::string& b : study.boundaries) per_boundary.push_back({case_name, b, {}});
    for (std::int64_t seed : c.options.seeds) {
      triaxial::TriaxialCase sc = base;
      sc.run.seed = seed;
      triaxial::CompareOptions o;
      o.out_dir = c.report_dir / "triaxial" / study.name / case_name / ("seed-" + std::to_string(seed));
      o.boundaries = study.boundaries;
      o.quiet = c.options.quiet;
      if (!c.options.quiet) std::fprintf(stderr, "report: %s seed %lld -> %s\n", case_name.c_str(),
                                          static_cast<long long>(seed), o.out_dir.c_str());
      const std::vector<triaxial::BoundaryComparison> rows = triaxial::run_comparison(sc, o);
      for (std::size_t k = 0; k < rows.size(); ++k) per_boundary[k].runs.push_back(rows[k]);
    }
    for (EnsembleRuns& e : per_boundary) {
      result.first_seed_dirs.push_back(e.runs.front().run_dir);
      result.ensembles.push_back(std::move(e));
    }
  }
  return result;
}

}  // namespace flexmem::report
