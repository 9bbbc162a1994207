#pragma once

#include <stdexcept>
#include <string>

namespace vl {

// Exceptions are for bad files, configs and command lines; they are caught
// once, in each tool's main (see tool_main.h). Expected run-time failures (a
// frame that does not localize) are statuses in result structs, never
// exceptions.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that is missing, unreadable, corrupt or cannot be written. The message
// names the file.
class FileError : public Error {
 public:
  FileError(const std::string& path, const std::string& problem)
      : Error(path + ": " + problem) {}
};

// An options struct or configuration value that is invalid. Tools exit 1.
class ConfigError : public Error {
 public:
  using Error::Error;
};

// A command line that cannot be honoured. Tools exit 2.
class UsageError : public Error {
 public:
  using Error::Error;
};

// Throws ConfigError(message) unless `condition` holds. For Check() methods of
// options structs.
inline void CheckOption(bool condition, const std::string& message) {
  if (!condition) throw ConfigError(message);
}

}  // namespace vl
