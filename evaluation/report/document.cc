#include "evaluation/report/document.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "localizer/base/csv.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

constexpr char kNone[] = "–";

std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}

// The table as CSV, "–" cells empty.
CsvWriter CsvOf(const ReportTable& table) {
  CsvWriter csv(table.header);
  for (const auto& row : table.rows) {
    std::vector<std::string> fields;
    for (const std::string& cell : row) {
      fields.push_back(cell == kNone ? "" : cell);
    }
    csv.AddRow(fields);
  }
  return csv;
}

// The check script records broken images and script errors into the DOM,
// where a headless browser's --dump-dom reveals them.
constexpr char kCheckScript[] =
    "(function(){var errors=[];\n"
    "window.addEventListener('error',function(e){errors.push("
    "e.message||('failed to load '+(e.target&&e.target.tagName)));},"
    "true);\n"
    "window.addEventListener('load',function(){var im=document.images,"
    "broken=0;for(var i=0;i<im.length;i++){if(!im[i].complete||"
    "im[i].naturalWidth===0)broken++;}\n"
    "var el=document.getElementById('vl-check');el.setAttribute("
    "'data-status',(broken===0&&errors.length===0)?'ok':'fail');\n"
    "el.textContent='images='+im.length+' broken='+broken+' errors='+"
    "errors.length+(errors.length?' '+errors.join('; '):'');});})();\n";

constexpr char kStyle[] =
    "body{font-family:sans-serif;margin:2em;}"
    "table{border-collapse:collapse;margin:1em 0;font-size:90%;}"
    "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right;}"
    "img{max-width:100%;}.csv{color:#666;font-size:85%;}"
    "#vl-check{display:none;}";

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string FormatNumber(std::optional<double> value, int digits) {
  if (!value || !std::isfinite(*value)) return kNone;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, *value);
  return buffer;
}

std::string FormatDelta(std::optional<double> now, std::optional<double> base,
                        int digits) {
  if (!now || !base) return kNone;
  const double d = *now - *base;
  return (d >= 0 ? "+" : "") + FormatNumber(d, digits);
}

ReportDocument::ReportDocument(std::string title, fs::path assets)
    : title_(std::move(title)), assets_(std::move(assets)) {
  md_ << "# " << title_ << "\n\n";
}

void ReportDocument::Heading(const std::string& text) {
  html_ << "<h2>" << HtmlEscape(text) << "</h2>\n";
  md_ << "\n## " << text << "\n\n";
}

void ReportDocument::Paragraph(const std::string& text) {
  html_ << "<p>" << HtmlEscape(text) << "</p>\n";
  md_ << text << "\n\n";
}

void ReportDocument::Table(const std::string& name, const ReportTable& table) {
  CsvOf(table).Write(assets_ / (name + ".csv"));
  html_ << "<table><tr>";
  md_ << "|";
  for (const auto& h : table.header) {
    html_ << "<th>" << HtmlEscape(h) << "</th>";
    md_ << " " << h << " |";
  }
  html_ << "</tr>\n";
  md_ << "\n|";
  for (std::size_t i = 0; i < table.header.size(); ++i) md_ << " --- |";
  md_ << "\n";
  for (const auto& row : table.rows) {
    html_ << "<tr>";
    md_ << "|";
    for (const auto& cell : row) {
      html_ << "<td>" << HtmlEscape(cell) << "</td>";
      md_ << " " << cell << " |";
    }
    html_ << "</tr>\n";
    md_ << "\n";
  }
  html_ << "</table>\n<p class=\"csv\">Numbers: report/" << HtmlEscape(name)
        << ".csv</p>\n";
  md_ << "\nNumbers: [report/" << name << ".csv](report/" << name
      << ".csv)\n\n";
}

void ReportDocument::Links(
    const std::vector<std::pair<std::string, std::string>>& links) {
  html_ << "<ul>\n";
  for (const auto& [href, text] : links) {
    html_ << "<li><a href=\"" << HtmlEscape(href) << "\">" << HtmlEscape(text)
          << "</a></li>\n";
    md_ << "- [" << text << "](" << href << ")\n";
  }
  html_ << "</ul>\n";
  md_ << "\n";
}

void ReportDocument::Figure(const fs::path& png, const std::string& title) {
  html_ << "<figure><img alt=\"" << HtmlEscape(title)
        << "\" src=\"data:image/png;base64," << Base64(ReadFile(png))
        << "\"><figcaption>" << HtmlEscape(title) << "</figcaption></figure>\n";
  md_ << "![" << title << "](report/" << png.filename().string() << ")\n\n";
}

std::string ReportDocument::Html() const {
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n<title>"
       << HtmlEscape(title_) << "</title>\n<script>\n"
       << kCheckScript << "</script>\n<style>" << kStyle
       << "</style>\n</head><body>\n<h1>" << HtmlEscape(title_) << "</h1>\n"
       << html_.str()
       << "<pre id=\"vl-check\" data-status=\"pending\"></pre>\n"
          "</body></html>\n";
  return page.str();
}

std::string ReportDocument::Markdown() const { return md_.str(); }

}  // namespace vl
