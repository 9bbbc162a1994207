#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vl {

// A numeric CSV with a header row, such as vl-localize's --diagnostics
// FRAMES.csv or vl-bench's per-run error CSV: whatever columns it has, by
// name. Cells that are empty or not numbers read as NaN.
struct CsvTable {
  std::vector<std::string> columns;                   // Header order.
  std::map<std::string, std::vector<double>> values;  // By column name.
  int rows = 0;

  bool Has(const std::string& column) const { return values.count(column) > 0; }
  // The column, or an empty vector when it is absent.
  const std::vector<double>& Column(const std::string& column) const;
};

// Throws FileError naming the file when it is missing, has no header or a row
// has more cells than the header.
CsvTable ReadCsvTable(const std::filesystem::path& path);

}  // namespace vl
