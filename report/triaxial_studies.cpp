#include "report/triaxial_studies.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "io/plot_script.hpp"
#include "triaxial/case.hpp"
#include "triaxial/compare_ensemble.hpp"

namespace flexmem::report {

namespace {

std::string case_name(const std::string& file) { return std::filesystem::path(file).stem().string(); }

std::filesystem::path case_dir(const TriaxialStudy& study, const std::string& file, const SectionContext& c) {
  return c.report_dir / "triaxial" / study.name / case_name(file);
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ",") + i;
  return s;
}

}  // namespace

std::vector<TriaxialStudy> paper_triaxial_studies() {
  return {
      {"T1", {"cases/T1-ball.toml"}, {"rigid", "ball", "fem"}},
      {"T2", {"cases/T2-ball.toml"}, {"rigid", "ball", "fem"}},
      {"thickness", {"cases/M1.toml", "cases/M2.toml", "cases/M3.toml"}, {"ball"}},
  };
}

MeanError EnsembleRuns::of(double triaxial::ShearMeasures::* measure) const {
  std::vector<double> values;
  for (const auto& m : measures) values.push_back(m.*measure);
  return mean_and_error(values);
}

MeanError paired(const EnsembleRuns& a, const EnsembleRuns& b,
                 const std::function<double(const triaxial::ShearMeasures&, const triaxial::ShearMeasures&)>& f) {
  std::vector<double> values;
  for (std::size_t i = 0; i < a.seeds.size(); ++i)
    for (std::size_t j = 0; j < b.seeds.size(); ++j)
      if (a.seeds[i] == b.seeds[j]) values.push_back(f(a.measures[i], b.measures[j]));
  return mean_and_error(values);
}

const EnsembleRuns* StudyResult::find(const std::string& name, const std::string& boundary) const {
  for (const EnsembleRuns& e : ensembles)
    if (e.case_name == name && e.boundary == boundary) return &e;
  return nullptr;
}

std::string compare_command(const TriaxialStudy& study, const std::string& case_file, const SectionContext& c) {
  std::string seeds;
  for (std::int64_t s : c.options.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(s);
  return "flexmem compare " + case_file + (c.options.quick ? " --quick" : "") + " --boundaries " + joined(study.boundaries) +
         " --seeds " + seeds + " --jobs " + std::to_string(c.options.jobs) + " --threads " + std::to_string(c.options.threads) +
         " --no-plots --out " + case_dir(study, case_file, c).string();
}

std::vector<StudyResult> run_studies(const std::vector<TriaxialStudy>& studies, const SectionContext& c) {
  std::vector<triaxial::EnsembleCase> cases;
  for (const TriaxialStudy& study : studies) {
    for (const std::string& file : study.case_files) {
      const std::filesystem::path path = io::find_project_file(file);
      if (path.empty()) throw Error("report: case file " + file + " not found (run from the source tree)");
      triaxial::TriaxialCase base = triaxial::read_triaxial_case(path);
      if (c.options.quick) base = triaxial::quick_variant(base);
      cases.push_back({base, case_dir(study, file, c), study.boundaries});
    }
  }
  triaxial::CompareEnsembleOptions o;
  o.seeds = c.options.seeds;
  o.jobs = c.options.jobs;
  o.threads = c.options.threads;
  o.plot = false;  // the report draws each study's figures from the study's statistics
  o.quiet = c.options.quiet;
  o.executable = c.options.executable;
  triaxial::run_compare_ensembles(cases, o);

  std::vector<StudyResult> results;
  for (const TriaxialStudy& study : studies) {
    StudyResult r;
    r.study = study;
    r.dir = c.report_dir / "triaxial" / study.name;
    for (const std::string& file : study.case_files) {
      for (const std::string& b : study.boundaries) {
        EnsembleRuns e;
        e.case_name = case_name(file);
        e.boundary = b;
        e.label = study.case_files.size() == 1 ? b : study.boundaries.size() == 1 ? e.case_name : e.case_name + " " + b;
        for (std::int64_t seed : c.options.seeds) {
          e.seeds.push_back(seed);
          r.members.push_back({e.label, seed, case_dir(study, file, c) / ("seed-" + std::to_string(seed)) / b});
        }
        r.ensembles.push_back(std::move(e));
      }
    }
    // One reading of the histories feeds both the curves and the measures.
    const triaxial::EnsembleHistories h = triaxial::read_ensemble_histories(r.members);
    for (std::size_t k = 0; k < h.series.size(); ++k)
      r.ensembles[k / c.options.seeds.size()].measures.push_back(triaxial::shear_measures(h.series[k].rows));
    r.tables = triaxial::ensemble_statistics(h.series, h.strain_interval);
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace flexmem::report
