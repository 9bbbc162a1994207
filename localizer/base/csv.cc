#include "localizer/base/csv.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <utility>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// Splits CSV text into records (see csv.h for the rules).
class RecordReader {
 public:
  RecordReader(const std::string& text, const std::string& file)
      : s_(text), file_(file) {}

  // The next record; false at the end of the text. Throws FileError.
  bool Next(CsvRow* record) {
    while (i_ < s_.size()) {
      const int start_line = line_;
      SkipBlanks();
      if (AtLineEnd()) {
        ConsumeLineEnd();
        continue;
      }
      if (s_[i_] == '#') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
        ConsumeLineEnd();
        continue;
      }
      record->line = start_line;
      record->fields.clear();
      ReadFields(&record->fields);
      return true;
    }
    return false;
  }

 private:
  void SkipBlanks() {
    while (i_ < s_.size() && IsBlank(s_[i_])) ++i_;
  }
  bool AtLineEnd() const {
    return i_ >= s_.size() || s_[i_] == '\n' ||
           (s_[i_] == '\r' && (i_ + 1 == s_.size() || s_[i_ + 1] == '\n'));
  }
  void ConsumeLineEnd() {
    if (i_ < s_.size() && s_[i_] == '\r') ++i_;
    if (i_ < s_.size() && s_[i_] == '\n') {
      ++i_;
      ++line_;
    }
  }
  [[noreturn]] void Fail(int line, const std::string& problem) const {
    throw FileError(file_, "line " + std::to_string(line) + ": " + problem);
  }

  void ReadFields(std::vector<std::string>* fields) {
    while (true) {
      SkipBlanks();
      fields->push_back(i_ < s_.size() && s_[i_] == '"' ? ReadQuoted()
                                                        : ReadPlain());
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      ConsumeLineEnd();
      return;
    }
  }

  std::string ReadPlain() {
    const std::size_t begin = i_;
    while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '\n') ++i_;
    std::size_t end = i_;
    while (end > begin && (IsBlank(s_[end - 1]) || s_[end - 1] == '\r')) --end;
    return s_.substr(begin, end - begin);
  }

  std::string ReadQuoted() {
    const int start_line = line_;
    std::string field;
    for (++i_;; ++i_) {
      if (i_ >= s_.size()) Fail(start_line, "unterminated quoted field");
      const char c = s_[i_];
      if (c == '"') {
        if (i_ + 1 < s_.size() && s_[i_ + 1] == '"') {
          field += '"';
          ++i_;
          continue;
        }
        ++i_;
        break;
      }
      if (c == '\n') ++line_;
      field += c;
    }
    SkipBlanks();
    if (!AtLineEnd() && s_[i_] != ',')
      Fail(line_, "text after a closing quote");
    return field;
  }

  const std::string& s_;
  const std::string file_;
  std::size_t i_ = 0;
  int line_ = 1;
};

// The whole field as a number (strtod's syntax), or nullopt.
std::optional<double> ParseNumber(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

bool NeedsQuotes(const std::string& field) {
  if (field.empty()) return false;
  if (IsBlank(field.front()) || IsBlank(field.back())) return true;
  return field.find_first_of(",\"\r\n") != std::string::npos;
}

std::string Quoted(const std::string& field) {
  std::string out = "\"";
  for (char c : field)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

CsvTable::CsvTable(std::filesystem::path file, std::vector<std::string> header,
                   std::vector<CsvRow> rows)
    : file_(std::move(file)),
      header_(std::move(header)),
      rows_(std::move(rows)) {
  values_.resize(header_.size());
  for (std::size_t c = 0; c < header_.size(); ++c) {
    values_[c].reserve(rows_.size());
    for (const CsvRow& row : rows_) {
      const std::optional<double> v =
          c < row.fields.size() ? ParseNumber(row.fields[c]) : std::nullopt;
      values_[c].push_back(
          v.value_or(std::numeric_limits<double>::quiet_NaN()));
    }
  }
}

int CsvTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

void CsvTable::RequireColumns(const std::vector<std::string>& names) const {
  for (const std::string& name : names) {
    if (Has(name)) continue;
    std::string have;
    for (const std::string& h : header_) have += (have.empty() ? "" : ",") + h;
    throw FileError(file_.string(),
                    "missing column '" + name + "' (header is '" + have + "')");
  }
}

const std::string& CsvTable::Text(const CsvRow& row, int column) const {
  return row.fields.at(static_cast<std::size_t>(column));
}

double CsvTable::Number(const CsvRow& row, int column) const {
  const std::string& text = Text(row, column);
  const std::optional<double> value = ParseNumber(text);
  if (!value || !std::isfinite(*value)) {
    throw FileError(file_.string(), "line " + std::to_string(row.line) +
                                        ": column '" + header_[column] +
                                        "' is not a number: '" + text + "'");
  }
  return *value;
}

const std::vector<double>& CsvTable::Values(const std::string& name) const {
  static const std::vector<double> kNone;
  const int c = Column(name);
  return c < 0 ? kNone : values_[c];
}

CsvTable ParseCsv(const std::string& text, const std::filesystem::path& file,
                  const CsvReadOptions& options) {
  RecordReader reader(text, file.string());
  CsvRow header;
  if (!reader.Next(&header)) {
    throw FileError(file.string(), "empty file (no header line)");
  }
  std::vector<CsvRow> rows;
  for (CsvRow row; reader.Next(&row);) {
    const std::size_t n = row.fields.size(), want = header.fields.size();
    if (n > want || (n < want && !options.allow_short_rows)) {
      throw FileError(file.string(), "line " + std::to_string(row.line) + ": " +
                                         std::to_string(n) +
                                         " fields, header has " +
                                         std::to_string(want));
    }
    row.fields.resize(want);
    rows.push_back(std::move(row));
  }
  return CsvTable(file, std::move(header.fields), std::move(rows));
}

CsvTable ReadCsv(const std::filesystem::path& path,
                 const CsvReadOptions& options) {
  return ParseCsv(ReadFile(path), path, options);
}

std::optional<std::vector<std::string>> SplitCsvRecord(
    const std::string& text) {
  try {
    RecordReader reader(text, "");
    CsvRow record;
    if (!reader.Next(&record)) return std::vector<std::string>{};
    CsvRow extra;
    if (reader.Next(&extra)) return std::nullopt;
    return record.fields;
  } catch (const FileError&) {
    return std::nullopt;
  }
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string& f = fields[i];
    // A lone empty field would be a blank line, a leading '#' a comment.
    const bool quote = NeedsQuotes(f) ||
                       (i == 0 && !f.empty() && f[0] == '#') ||
                       (fields.size() == 1 && f.empty());
    if (i > 0) line += ',';
    line += quote ? Quoted(f) : f;
  }
  return line + "\n";
}

std::string FormatFixed(double value, int decimals) {
  char text[512];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string FormatGeneral(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*g", digits, value);
  return text;
}

CsvWriter::CsvWriter(const std::vector<std::string>& header)
    : columns_(header.size()), text_(CsvLine(header)) {}

void CsvWriter::AddRow(const std::vector<std::string>& fields) {
  if (fields.size() != columns_) {
    throw std::logic_error("CSV row of " + std::to_string(fields.size()) +
                           " fields for " + std::to_string(columns_) +
                           " columns");
  }
  text_ += CsvLine(fields);
}

void CsvWriter::AddComment(const std::string& text) {
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    text_ += "# " + text.substr(begin, end - begin) + "\n";
    begin = end + 1;
  }
}

void CsvWriter::Write(const std::filesystem::path& path) const {
  WriteFileAtomic(path, text_);
}

}  // namespace vl
