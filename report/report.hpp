#pragma once
// `flexmem report`: everything the paper's §4–§8 shows, run (or reused) and written as one
// self-contained DIR/index.html. Each section works in DIR/<section id>/ and keeps its finished
// HTML fragment there (section.html), so an interrupted report resumes where it stopped and a
// finished section is never rerun; the page is assembled from the fragments at the end.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flexmem::report {

struct ReportOptions {
  std::filesystem::path out_dir = "report";
  bool quick = false;               // small sizes (minutes): ratios 10-20, --quick triaxial specimens
  std::vector<std::int64_t> seeds;  // packing seeds of the triaxial ensembles (empty: 1 quick, 1-4 full)
  int threads = 1;                  // OpenMP threads per triaxial run
  int jobs = 1;                     // triaxial processes at a time (one per case and seed)
  bool quiet = false;               // no progress lines from the runs
  std::filesystem::path executable; // the flexmem binary that runs the triaxial cases, one process each
};

// What a section's build function gets.
struct SectionContext {
  std::filesystem::path dir;        // DIR/<section id>, created
  std::filesystem::path report_dir; // DIR
  ReportOptions options;            // seeds resolved
  std::string commit;               // source commit that is building this section
  std::string invocation;           // the `flexmem report ...` command line, for captions
};

struct ReportSection {
  std::string id, title;
  std::function<std::string(const SectionContext&)> build;  // returns the HTML fragment
};

// The sections in page order (report/sections.cpp).
const std::vector<ReportSection>& report_sections();

// `git describe` of the source tree this binary was built from, or "unknown (...)".
std::string source_commit();

// Runs or reuses every section, writes DIR/index.html atomically and returns its path.
// `progress` gets one line per section.
std::filesystem::path run_report(const ReportOptions& options, const std::function<void(const std::string&)>& progress);

}  // namespace flexmem::report
