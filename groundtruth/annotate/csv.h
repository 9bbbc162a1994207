#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace vl::annotate {

// A comma-separated table with a header line, as the annotation files use
// (CLICKS.csv, MARKS.csv, landmarks.csv, path.csv, control_points.csv). Fields
// are plain (no quoting); blank lines and lines starting with '#' are skipped.
struct CsvTable {
  std::filesystem::path file;
  std::vector<std::string> header;
  struct Row {
    int line = 0;  // 1-based line number in the file, for error messages.
    std::vector<std::string> fields;
  };
  std::vector<Row> rows;

  // Index of the column named `name`, or -1.
  int Column(const std::string& name) const;
  // Throws FileError naming the file unless every name is a column.
  void RequireColumns(const std::vector<std::string>& names) const;
  // Field `column` of `row` as a finite double; throws FileError naming the
  // file, line and column otherwise.
  double Number(const Row& row, int column) const;
  const std::string& Text(const Row& row, int column) const;
};

// Throws FileError naming the file for a missing or empty file, and naming the
// line for a row whose field count differs from the header's.
CsvTable ReadCsv(const std::filesystem::path& path);

// Splits `text` at commas, trimming spaces around each field.
std::vector<std::string> SplitFields(const std::string& text);

}  // namespace vl::annotate
