#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace vl {

// The one way vl starts a child process: arguments as a vector (no shell, so
// nothing to quote), stdin from /dev/null, stdout and stderr inherited,
// logged to a file and/or captured, an optional timeout and CPU budget; the
// child dies with its parent.
struct ProcessOptions {
  // argv[0] is the program: a path, or a bare name looked up on PATH.
  std::vector<std::string> argv;
  // NAME=VALUE entries set in the child's environment, over the parent's.
  std::vector<std::string> environment;
  // stdout and stderr both go here (truncated first, unless append_log);
  // empty = not logged.
  std::filesystem::path log_file;
  bool append_log = false;  // Append to log_file instead of truncating it.
  // Captured streams are read into ProcessResult::stdout_text / stderr_text
  // (and still written to log_file when one is given). A stream neither
  // logged nor captured is inherited from the parent.
  bool capture_stdout = false;
  bool capture_stderr = false;
  // Seconds after which the child is killed (SIGKILL); 0 = no limit.
  double timeout_s = 0.0;
  // Restrict the child to the first this many CPUs this process may use
  // (FirstAllowedCpus in cpu_affinity.h); 0 = inherit the parent's set.
  int cpus = 0;
  // SIGKILL the child when this process dies before it (Linux's parent-death
  // signal), so that no tool vl starts outlives a killed caller: a rerun
  // would meet it still writing the job's folder, or an sbatch submitting a
  // job the caller never recorded. False only for a child meant to outlive
  // its caller.
  bool die_with_parent = true;
  // Called (in the calling thread) with the child's pid once the program
  // runs, before waiting for it: for signalling it from another thread.
  // Empty = not called.
  std::function<void(int pid)> on_start;
};

struct ProcessResult {
  bool started = false;     // False if the program could not be executed.
  std::string start_error;  // Why it could not start (empty if it did).
  int exit_code = -1;       // The child's exit status; -1 if it did not exit.
  int signal = 0;           // The signal that ended it, or 0.
  bool timed_out = false;   // Killed because timeout_s passed.
  double wall_s = 0.0;      // Seconds from start to exit.
  std::string stdout_text;  // With capture_stdout.
  std::string stderr_text;  // With capture_stderr.

  bool ok() const { return started && exit_code == 0; }
  // "exit 1", "killed by signal 9", "timed out after 5 s", "could not
  // start".
  std::string Describe() const;
};

// Runs a program to completion. Blocks in poll/waitpid (no polling loops):
// with neither a timeout nor captured output, only in waitpid. A program
// that cannot be started is a status in the result (and logged), not an
// exception; FileError only when log_file cannot be opened.
ProcessResult RunProcess(const ProcessOptions& options);

// Finds tool `name`: in `dir` if given, else next to the running executable,
// else on PATH. Empty if not found.
std::filesystem::path FindTool(const std::string& name,
                               const std::filesystem::path& dir);

// Finds `name` on PATH as execvp would; empty if not found.
std::filesystem::path FindOnPath(const std::string& name);

}  // namespace vl
