#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vl {

// Reads a whole file; throws FileError naming the file if it cannot.
std::string ReadFile(const std::filesystem::path& path);

// The lines of a text file's `contents` that hold data: not blank and not a
// '#' comment, each with its 1-based line number for error messages.
std::vector<std::pair<int, std::string>> DataLines(const std::string& contents);

// The one finite number on `line` (surrounding blanks allowed), or nullopt if
// the line holds anything else.
std::optional<double> ParseSingleNumber(const std::string& line);

// A times file (an image folder's, KITTI's times.txt): one time in seconds per
// line, increasing, '#' comments. Throws FileError naming the file and line
// (a time that repeats or goes back).
std::vector<double> ReadTimesFile(const std::filesystem::path& path);

// Writes `contents` to `path` atomically: to a temporary file beside it, then
// renamed over it, so a reader (or a crash) never sees a half-written file and
// an existing file survives a failed write.
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::string& contents);

// The same for writers that stream: write to stream(), then Commit(). Without
// Commit() (an exception on the way) the temporary file is removed and `path`
// is untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return stream_; }
  // The temporary path, for writers that need a file name (OpenCV, FFmpeg).
  const std::filesystem::path& temp_path() const { return temp_path_; }
  // Flushes, checks for write errors and renames into place.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

// Creates `dir` (and parents) if needed and checks that it is writable; throws
// FileError naming it otherwise.
void EnsureWritableDirectory(const std::filesystem::path& dir);

}  // namespace vl
