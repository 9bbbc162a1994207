#pragma once

#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace vl {

// A table of a report: shown in the page and saved as CSV beside it.
struct ReportTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// `value` with `digits` decimals; "–" when there is none or it is not finite.
std::string FormatNumber(std::optional<double> value, int digits = 3);
// now - base with a sign ("+0.050"); "–" unless both are there.
std::string FormatDelta(std::optional<double> now, std::optional<double> base,
                        int digits = 3);

// `text` with &, <, > and " escaped, for HTML text and attribute values.
std::string HtmlEscape(const std::string& text);

// Writes one report as a self-contained HTML page and as Markdown, with its
// tables saved as CSV and its images in `assets` (DIR/report/). Sections are
// added in order; Html() and Markdown() give the documents.
class ReportDocument {
 public:
  ReportDocument(std::string title, std::filesystem::path assets);

  void Heading(const std::string& text);
  void Paragraph(const std::string& text);
  // Shows the table and saves it as assets/NAME.csv ("–" cells empty).
  void Table(const std::string& name, const ReportTable& table);
  // A list of links (HREF, TEXT) to pages beside this one.
  void Links(const std::vector<std::pair<std::string, std::string>>& links);
  // Embeds the PNG (base64 in the page, linked from the Markdown).
  void Figure(const std::filesystem::path& png, const std::string& title);

  // The page, with a script that records broken images and script errors
  // into the DOM (read back by a headless browser's --dump-dom).
  std::string Html() const;
  std::string Markdown() const;
  const std::filesystem::path& assets() const { return assets_; }

 private:
  std::string title_;
  std::filesystem::path assets_;
  std::ostringstream html_, md_;
};

}  // namespace vl
