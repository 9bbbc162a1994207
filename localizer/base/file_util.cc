#include "localizer/base/file_util.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

#include "localizer/base/error.h"

namespace vl {
namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path.string(), "no such file");
  if (fs::is_directory(path, ec))
    throw FileError(path.string(), "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError(path.string(),
                    std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw FileError(path.string(), "read error");
  return buffer.str();
}

std::vector<std::pair<int, std::string>> DataLines(
    const std::string& contents) {
  std::istringstream in(contents);
  std::vector<std::pair<int, std::string>> lines;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    lines.emplace_back(number, line);
  }
  return lines;
}

std::optional<double> ParseSingleNumber(const std::string& line) {
  const char* begin = line.data();
  const char* end = begin + line.size();
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (begin < end && blank(*begin)) ++begin;
  while (end > begin && blank(end[-1])) --end;
  // from_chars rejects a leading '+', which hand-written files do use.
  if (begin < end && *begin == '+') {
    ++begin;
    if (begin < end && *begin == '-') return std::nullopt;
  }
  double value = 0.0;
  const auto result = std::from_chars(begin, end, value);
  if (begin == end || result.ec != std::errc() || result.ptr != end ||
      !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::vector<double> ReadTimesFile(const std::filesystem::path& path) {
  std::vector<double> times;
  for (const auto& [number, line] : DataLines(ReadFile(path))) {
    const std::optional<double> t = ParseSingleNumber(line);
    if (!t) {
      throw FileError(path.string(), "line " + std::to_string(number) +
                                         ": expected one time in seconds");
    }
    if (!times.empty() && !(*t > times.back())) {
      throw FileError(
          path.string(),
          "line " + std::to_string(number) + ": time " +
              std::string(*t == times.back() ? "repeats" : "goes back") + " (" +
              std::to_string(*t) + " s after " + std::to_string(times.back()) +
              " s)");
    }
    times.push_back(*t);
  }
  return times;
}

namespace {
fs::path TempPathFor(const fs::path& path) {
  static std::atomic<int> counter{0};
  fs::path temp = path;
  temp +=
      ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return temp;
}
}  // namespace

void WriteFileAtomic(const fs::path& path, const std::string& contents) {
  AtomicFile file(path);
  file.stream().write(contents.data(),
                      static_cast<std::streamsize>(contents.size()));
  file.Commit();
}

AtomicFile::AtomicFile(fs::path path)
    : path_(std::move(path)), temp_path_(TempPathFor(path_)) {
  stream_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    throw FileError(path_.string(),
                    std::string("cannot write: ") + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    stream_.close();
    std::error_code ec;
    fs::remove(temp_path_, ec);
  }
}

void AtomicFile::Commit() {
  stream_.flush();
  stream_.close();
  if (!stream_) {
    throw FileError(path_.string(), "write failed (disk full?)");
  }
  std::error_code ec;
  fs::rename(temp_path_, path_, ec);
  if (ec)
    throw FileError(path_.string(),
                    "cannot rename into place: " + ec.message());
  committed_ = true;
}

void EnsureWritableDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw FileError(dir.string(), "cannot create directory: " + ec.message());
  if (!fs::is_directory(dir)) throw FileError(dir.string(), "not a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    throw FileError(dir.string(), "not writable");
}

}  // namespace vl
