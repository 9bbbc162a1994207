#pragma once

#include <filesystem>

namespace vl {

// An exclusive advisory lock (flock) on `path`, created if missing, held for
// the object's lifetime: writers of a shared file (a catalogue's index) take
// it around read-modify-write so that concurrent processes lose no update.
// Blocks until the lock is free; throws FileError naming the file if it
// cannot be opened or locked. The lock file itself stays (removing it would
// let a waiting writer lock a file the next one no longer sees).
class FileLock {
 public:
  explicit FileLock(const std::filesystem::path& path);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace vl
