#include "groundtruth/annotate/csv.h"

#include <cmath>
#include <sstream>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl::annotate {

namespace {
std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}
}  // namespace

std::vector<std::string> SplitFields(const std::string& text) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(text);
  while (std::getline(in, field, ',')) fields.push_back(Trim(field));
  if (!text.empty() && text.back() == ',') fields.push_back("");
  return fields;
}

int CsvTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

void CsvTable::RequireColumns(const std::vector<std::string>& names) const {
  for (const auto& name : names) {
    if (Column(name) < 0) {
      std::string have;
      for (const auto& h : header) have += (have.empty() ? "" : ",") + h;
      throw FileError(file.string(), "line 1: missing column '" + name +
                                         "' (header is '" + have + "')");
    }
  }
}

const std::string& CsvTable::Text(const Row& row, int column) const {
  return row.fields.at(static_cast<std::size_t>(column));
}

double CsvTable::Number(const Row& row, int column) const {
  const std::string& text = Text(row, column);
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw FileError(file.string(), "line " + std::to_string(row.line) +
                                       ": column '" + header[column] +
                                       "' is not a number: '" + text + "'");
  }
  return value;
}

CsvTable ReadCsv(const std::filesystem::path& path) {
  const std::string contents = ReadFile(path);
  CsvTable table;
  table.file = path;
  std::istringstream in(contents);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    auto fields = SplitFields(trimmed);
    if (table.header.empty()) {
      table.header = std::move(fields);
      continue;
    }
    if (fields.size() != table.header.size()) {
      throw FileError(path.string(), "line " + std::to_string(number) + ": " +
                                         std::to_string(fields.size()) +
                                         " fields, header has " +
                                         std::to_string(table.header.size()));
    }
    table.rows.push_back({number, std::move(fields)});
  }
  if (table.header.empty())
    throw FileError(path.string(), "empty file (no header line)");
  return table;
}

}  // namespace vl::annotate
