#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vl {

// The one CSV reader and writer of vl: every CSV it reads or writes (frame
// diagnostics, per-frame errors, control points, landmarks, marks, paths,
// clicks, locations, run tables) goes through here.
//
// Reading follows RFC 4180: fields separated by commas, records by LF or
// CRLF; a field in double quotes may hold commas, CR, LF and doubled quotes
// (""). On top of it, for hand-written files: blank lines and lines whose
// first non-blank character is '#' are skipped, and blanks around a field
// (outside its quotes) are dropped. The first record is the header.
// Writing quotes a field only where reading it back needs it, so plain
// fields come out exactly as given.

// One record, with the 1-based line it starts on (for error messages).
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;  // As many as the header has.
};

struct CsvReadOptions {
  // Rows shorter than the header read their missing fields as empty
  // (numeric tables whose rows may stop early); otherwise such a row is an
  // error. Rows longer than the header are always an error.
  bool allow_short_rows = false;
};

// A CSV table: a header and rows, columns by name. Built by ReadCsv or
// ParseCsv; immutable.
class CsvTable {
 public:
  CsvTable(std::filesystem::path file, std::vector<std::string> header,
           std::vector<CsvRow> rows);

  // The file it was read from, named in errors (may be empty).
  const std::filesystem::path& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  const std::vector<CsvRow>& rows() const { return rows_; }
  int size() const { return static_cast<int>(rows_.size()); }

  // Index of the column named `name`, or -1.
  int Column(const std::string& name) const;
  bool Has(const std::string& name) const { return Column(name) >= 0; }
  // Throws FileError naming the file and the header unless every name is a
  // column.
  void RequireColumns(const std::vector<std::string>& names) const;

  // Field `column` of `row`.
  const std::string& Text(const CsvRow& row, int column) const;
  // Field `column` of `row` as a finite number; throws FileError naming the
  // file, line and column otherwise.
  double Number(const CsvRow& row, int column) const;
  // Column `name` as numbers, one per row, NaN where a cell is empty or not
  // a number; empty when there is no such column.
  const std::vector<double>& Values(const std::string& name) const;

 private:
  std::filesystem::path file_;
  std::vector<std::string> header_;
  std::vector<CsvRow> rows_;
  std::vector<std::vector<double>> values_;  // Per column, per row.
};

// Reads a CSV file. Throws FileError naming the file for a missing or empty
// file (no header), and naming the line for an unterminated quoted field,
// text after a closing quote or a row whose field count differs from the
// header's.
CsvTable ReadCsv(const std::filesystem::path& path,
                 const CsvReadOptions& options = {});
// The same on text; `file` is the name its errors give.
CsvTable ParseCsv(const std::string& text, const std::filesystem::path& file,
                  const CsvReadOptions& options = {});

// The fields of one CSV record (such as a command-line value
// "41.5,-87.25,180"), under the reading rules above; nullopt if malformed.
std::optional<std::vector<std::string>> SplitCsvRecord(const std::string& text);

// One record as CSV text, ending in "\n": fields joined by commas, each
// quoted (quotes doubled) only when it holds a comma, quote, CR or LF, starts
// or ends with a blank, or would read back as a comment or a blank line.
std::string CsvLine(const std::vector<std::string>& fields);

// Numbers as text (CSV fields): with `decimals` digits after the point
// ("%.*f"), or with up to `digits` significant digits ("%.*g", as a stream
// prints with std::setprecision(digits)).
std::string FormatFixed(double value, int decimals);
std::string FormatGeneral(double value, int digits);

// Builds a CSV file row by row.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header);

  // Appends one row; throws std::logic_error unless it has as many fields as
  // the header.
  void AddRow(const std::vector<std::string>& fields);
  // Appends the comment line "# text" (for each line of `text`).
  void AddComment(const std::string& text);

  const std::string& text() const { return text_; }
  // Writes text() to `path` atomically (WriteFileAtomic).
  void Write(const std::filesystem::path& path) const;

 private:
  std::size_t columns_;
  std::string text_;
};

}  // namespace vl
