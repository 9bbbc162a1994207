#include "localizer/base/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "localizer/base/error.h"

namespace vl {

FileLock::FileLock(const std::filesystem::path& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw FileError(path.string(), std::string("cannot open lock file: ") +
                                       std::strerror(errno));
  }
  int rc = 0;
  do {
    rc = ::flock(fd_, LOCK_EX);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw FileError(path.string(), "cannot lock: " + reason);
  }
}

FileLock::~FileLock() {
  // Closing the descriptor releases the flock.
  ::close(fd_);
}

}  // namespace vl
