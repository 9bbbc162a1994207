#include "evaluation/bench/subprocess.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <spdlog/spdlog.h>

namespace vl {

std::string ProcessResult::Describe() const {
  if (!started) return "could not start";
  if (signal != 0) return "killed by signal " + std::to_string(signal);
  return "exit " + std::to_string(exit_code);
}

std::vector<int> AllowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return cpus;
  for (int i = 0; i < CPU_SETSIZE; ++i) {
    if (CPU_ISSET(i, &set)) cpus.push_back(i);
  }
  return cpus;
}

ProcessResult RunProcess(const ProcessOptions& options) {
  ProcessResult result;
  if (options.argv.empty()) return result;
  // Everything the child needs is prepared before fork: after it, only
  // async-signal-safe calls.
  std::vector<char*> argv;
  for (const std::string& a : options.argv) {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  cpu_set_t set;
  CPU_ZERO(&set);
  if (options.cpus > 0) {
    const std::vector<int> allowed = AllowedCpus();
    for (int i = 0; i < options.cpus && i < static_cast<int>(allowed.size());
         ++i) {
      CPU_SET(allowed[i], &set);
    }
  }
  int log_fd = -1;
  if (!options.log_file.empty()) {
    log_fd = ::open(options.log_file.c_str(),
                    O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      spdlog::error("cannot write {}", options.log_file.string());
      return result;
    }
  }
  int pipe_fd[2];  // Reports exec failure: closed on a successful exec.
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0) {
    if (log_fd >= 0) ::close(log_fd);
    return result;
  }
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fd[0]);
    if (log_fd >= 0) {
      ::dup2(log_fd, STDOUT_FILENO);
      ::dup2(log_fd, STDERR_FILENO);
    }
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    if (options.cpus > 0) sched_setaffinity(0, sizeof(set), &set);
    ::execv(argv[0], argv.data());
    const int error = errno;
    [[maybe_unused]] ssize_t n = ::write(pipe_fd[1], &error, sizeof(error));
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  if (log_fd >= 0) ::close(log_fd);
  if (pid < 0) {
    ::close(pipe_fd[0]);
    return result;
  }
  int exec_error = 0;
  const ssize_t n = ::read(pipe_fd[0], &exec_error, sizeof(exec_error));
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (n == sizeof(exec_error)) {
    spdlog::error("cannot execute {}: {}", options.argv[0],
                  std::strerror(exec_error));
    return result;
  }
  result.started = true;
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::filesystem::path FindTool(const std::string& name,
                               const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const auto executable = [](const fs::path& p) {
    return fs::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0;
  };
  if (!dir.empty()) {
    const fs::path p = fs::absolute(dir / name);
    return executable(p) ? p : fs::path();
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && executable(self.parent_path() / name)) {
    return self.parent_path() / name;
  }
  if (const char* path = std::getenv("PATH")) {
    std::stringstream in(path);
    std::string entry;
    while (std::getline(in, entry, ':')) {
      if (!entry.empty() && executable(fs::path(entry) / name)) {
        return fs::absolute(fs::path(entry) / name);
      }
    }
  }
  return {};
}

}  // namespace vl
