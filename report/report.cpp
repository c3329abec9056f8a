#include "report/report.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "report/html.hpp"

namespace flexmem::report {

std::string source_commit() {
  const std::string command = std::string("git -C '") + FLEXMEM_SOURCE_DIR + "' describe --always --dirty --abbrev=12 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  if (pipe) {
    std::array<char, 128> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe.get())) out += buffer.data();
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown (the source tree is not a git checkout)" : out;
}

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string invocation(const ReportOptions& o) {
  std::string s = "flexmem report";
  if (o.quick) s += " --quick";
  s += " --seeds ";
  for (std::size_t i = 0; i < o.seeds.size(); ++i) s += (i ? "," : "") + std::to_string(o.seeds[i]);
  s += " --jobs " + std::to_string(o.jobs) + " --threads " + std::to_string(o.threads) + " --out " + o.out_dir.string();
  return s;
}

}  // namespace

std::filesystem::path run_report(const ReportOptions& options, const std::function<void(const std::string&)>& progress) {
  ReportOptions o = options;
  if (o.seeds.empty()) o.seeds = o.quick ? std::vector<std::int64_t>{1} : std::vector<std::int64_t>{1, 2, 3, 4};
  for (std::size_t k = 0; k < o.seeds.size(); ++k) {
    const std::int64_t s = o.seeds[k];
    if (s < 0) throw Error("report --seeds: seed " + std::to_string(s) + " is negative; seeds are integers >= 0");
    for (std::size_t j = 0; j < k; ++j)
      if (o.seeds[j] == s) throw Error("report --seeds: seed " + std::to_string(s) + " is given twice");
  }
  if (o.threads < 0) throw Error("report --threads: " + std::to_string(o.threads) + " is negative; 0 = automatic");
  if (o.jobs < 1 || o.jobs > 1024)
    throw Error("report --jobs: " + std::to_string(o.jobs) + " is outside [1, 1024] (triaxial processes at a time)");
  io::ensure_writable_directory(o.out_dir);

  const std::string commit = source_commit();
  const std::vector<ReportSection>& sections = report_sections();
  std::vector<html::SectionHtml> parts;
  for (std::size_t k = 0; k < sections.size(); ++k) {
    const ReportSection& s = sections[k];
    const std::filesystem::path dir = o.out_dir / s.id;
    const std::filesystem::path done = dir / "section.html";
    const std::string head = "[" + std::to_string(k + 1) + "/" + std::to_string(sections.size()) + "] " + s.title;
    std::string body;
    if (std::filesystem::exists(done)) {
      progress(head + ": reused " + done.string());
      body = read_text(done);
    } else {
      progress(head + ": running in " + dir.string());
      io::ensure_writable_directory(dir);
      body = s.build(SectionContext{dir, o.out_dir, o, commit, invocation(o)});
      io::write_file_atomically(done, body);
    }
    parts.push_back({s.id, s.title, body});
  }
  const std::filesystem::path index = o.out_dir / "index.html";
  const std::string subtitle = "flexmem report" + std::string(o.quick ? " (quick sizes: for checking the pipeline, "
                                                                        "not for conclusions)" : "") +
                               ". Each section names the command and the commit that made it.";
  io::write_file_atomically(index, html::page("flexmem: flexible-membrane triaxial tests, the paper's results rerun",
                                              subtitle, parts));
  return index;
}

}  // namespace flexmem::report
