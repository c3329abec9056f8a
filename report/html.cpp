#include "report/html.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>

namespace flexmem::report::html {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table>\n<tr>";
  for (const std::string& h : header) out += "<th>" + escape(h) + "</th>";
  out += "</tr>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (const std::string& cell : row) out += "<td>" + escape(cell) + "</td>";
    out += "</tr>\n";
  }
  return out + "</table>\n";
}

namespace {

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int shift = 18; shift >= 0; shift -= 6) out += alphabet[(v >> shift) & 63];
  }
  if (i < bytes.size()) {  // one or two bytes left: pad with '='
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace

std::string figure(const std::filesystem::path& png, const std::string& caption, bool wide) {
  std::ifstream in(png, std::ios::binary);
  if (!in) {
    return "<p class=\"missing\">figure missing: " + escape(png.string()) + " was not written (" + escape(caption) +
           ")</p>\n";
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return std::string(wide ? "<figure class=\"wide\">" : "<figure>") + "<img alt=\"" + escape(png.filename().string()) + "\" src=\"data:image/png;base64," + base64(bytes) +
         "\"><figcaption>" + escape(caption) + "</figcaption></figure>\n";
}

std::string command(const std::string& text) { return "<pre class=\"command\">" + escape(text) + "</pre>\n"; }

std::string page(const std::string& title, const std::string& subtitle, const std::vector<SectionHtml>& sections) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + escape(title) +
      "</title>\n<style>\n"
      "body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em;line-height:1.4;color:#222}\n"
      "table{border-collapse:collapse;margin:0.8em 0}td,th{border:1px solid #bbb;padding:0.2em 0.6em;text-align:right}\n"
      "th{background:#eee}td:first-child{text-align:left;white-space:nowrap}td.text,th.text{text-align:left}\n"
      "figure{margin:1em 1em 1em 0;display:inline-block;vertical-align:top;width:640px;max-width:100%}figure img{width:100%}\n"
      "figure.wide{width:100%}figcaption{font-size:0.85em;color:#444}\n"
      "pre.command{background:#f4f4f4;padding:0.4em;white-space:pre-wrap;overflow-wrap:anywhere}\n"
      ".missing{color:#a00}.verdict-holds{color:#070}.verdict-fails{color:#a00}.verdict-open{color:#a60}\n"
      "</style>\n</head>\n<body>\n<h1>" +
      escape(title) + "</h1>\n<p>" + escape(subtitle) + "</p>\n<ol>\n";
  for (const SectionHtml& s : sections) out += "<li><a href=\"#" + s.id + "\">" + escape(s.title) + "</a></li>\n";
  out += "</ol>\n";
  for (const SectionHtml& s : sections)
    out += "<section id=\"" + s.id + "\">\n<h2>" + escape(s.title) + "</h2>\n" + s.body + "</section>\n";
  return out + "</body>\n</html>\n";
}

std::string number(double value, const char* format) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace flexmem::report::html
