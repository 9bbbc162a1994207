#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace vl {

struct ProcessOptions {
  std::vector<std::string> argv;  // argv[0] is the program (a path).
  // stdout and stderr go here (truncated first); empty = inherited.
  std::filesystem::path log_file;
  // Restrict the child to this many CPUs (the first ones the parent may use,
  // via sched_setaffinity); 0 = inherit the parent's set.
  int cpus = 0;
};

struct ProcessResult {
  int exit_code = -1;    // The child's exit status; -1 if it did not exit.
  int signal = 0;        // The signal that ended it, or 0.
  double wall_s = 0.0;   // Seconds from start to exit.
  bool started = false;  // False if the program could not be executed.

  bool ok() const { return started && exit_code == 0; }
  std::string Describe() const;  // "exit 1", "signal 9", "could not start".
};

// Runs a program to completion (blocking in waitpid, no polling).
ProcessResult RunProcess(const ProcessOptions& options);

// The CPUs this process may use, in order.
std::vector<int> AllowedCpus();

// Finds tool `name`: in `dir` if given, else next to the running executable,
// else on PATH. Empty if not found.
std::filesystem::path FindTool(const std::string& name,
                               const std::filesystem::path& dir);

}  // namespace vl
