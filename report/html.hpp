#pragma once
// The few HTML pieces the report needs: escaped text, tables, embedded PNG figures, the page.
#include <filesystem>
#include <string>
#include <vector>

namespace flexmem::report::html {

std::string escape(const std::string& text);

// A table with a header row; cells are escaped.
std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

// The PNG embedded as a data URI (the page stays one file) with a caption; a missing PNG
// becomes a visible note naming the file, so a report is never silently short of a figure.
// `wide`: the page's full width (a figure of several panels).
std::string figure(const std::filesystem::path& png, const std::string& caption, bool wide = false);

// `text` shown as a command line.
std::string command(const std::string& text);

// The whole page: title, generation line, a table of contents and the sections' fragments.
struct SectionHtml {
  std::string id, title, body;
};
std::string page(const std::string& title, const std::string& subtitle, const std::vector<SectionHtml>& sections);

// printf-style number formatting for table cells.
std::string number(double value, const char* format = "%.4g");

}  // namespace flexmem::report::html
