#include "evaluation/metrics/diagnostics.h"

#include <charconv>
#include <limits>
#include <sstream>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos
                        ? std::string()
                        : cell.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double ToNumber(const std::string& cell) {
  double value = std::numeric_limits<double>::quiet_NaN();
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return value;
}

}  // namespace

const std::vector<double>& CsvTable::Column(const std::string& column) const {
  static const std::vector<double> kEmpty;
  const auto it = values.find(column);
  return it == values.end() ? kEmpty : it->second;
}

CsvTable ReadCsvTable(const std::filesystem::path& path) {
  std::istringstream in(ReadFile(path));
  CsvTable table;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    table.columns = SplitCells(line);
    break;
  }
  if (table.columns.empty()) throw FileError(path.string(), "no CSV header");
  for (const std::string& c : table.columns) table.values[c];
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const std::vector<std::string> cells = SplitCells(line);
    if (cells.size() > table.columns.size()) {
      throw FileError(path.string(), "row " + std::to_string(line_number) +
                                         " has more cells than the header");
    }
    for (std::size_t i = 0; i < table.columns.size(); ++i) {
      table.values[table.columns[i]].push_back(
          i < cells.size() ? ToNumber(cells[i])
                           : std::numeric_limits<double>::quiet_NaN());
    }
    ++table.rows;
  }
  return table;
}

}  // namespace vl
