#include "localizer/base/process.h"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <spdlog/spdlog.h>

#include "localizer/base/cpu_affinity.h"

extern char** environ;

namespace vl {
namespace fs = std::filesystem;

namespace {

bool IsExecutable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// The parent's environment with `extra` NAME=VALUE entries set over it.
std::vector<std::string> ChildEnvironment(
    const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const std::string& x : extra) {
      replaced = replaced || x.substr(0, x.find('=')) == name;
    }
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

std::vector<char*> CStrings(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (const std::string& s : strings)
    out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

// A file descriptor closed when it goes out of scope.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { Reset(); }
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void Reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

bool MakePipe(Fd* read_end, Fd* write_end) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return false;
  read_end->Reset(fds[0]);
  write_end->Reset(fds[1]);
  return true;
}

// Everything the child needs, prepared before fork: after it, the child makes
// only async-signal-safe calls.
struct ChildSetup {
  std::string program;
  std::vector<std::string> argv;
  std::vector<std::string> env;
  int stdout_fd = -1;  // -1: inherited.
  int stderr_fd = -1;
  int null_fd = -1;
  bool pin = false;
  cpu_set_t cpus;
  pid_t die_with = 0;  // > 0: the parent whose death kills the child.
  int error_fd = -1;   // Receives errno when exec fails.
};

[[noreturn]] void ExecChild(const ChildSetup& s, char* const* argv,
                            char* const* envp) {
  if (s.stdout_fd >= 0) ::dup2(s.stdout_fd, STDOUT_FILENO);
  if (s.stderr_fd >= 0) ::dup2(s.stderr_fd, STDERR_FILENO);
  if (s.null_fd >= 0) ::dup2(s.null_fd, STDIN_FILENO);
  if (s.pin) sched_setaffinity(0, sizeof(s.cpus), &s.cpus);
  if (s.die_with > 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != s.die_with) ::_exit(127);  // It died before prctl.
  }
  ::execve(s.program.c_str(), argv, envp);
  const int error = errno;
  [[maybe_unused]] ssize_t n = ::write(s.error_fd, &error, sizeof(error));
  ::_exit(127);
}

// One captured stream: the pipe's read end and where its bytes go.
struct Capture {
  Fd fd;
  std::string* text = nullptr;
  int log_fd = -1;  // Also written here when >= 0.
};

// Reads what is available; false at end of file or error.
bool Drain(Capture* c) {
  char buffer[65536];
  const ssize_t n = ::read(c->fd.get(), buffer, sizeof(buffer));
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) return false;
  c->text->append(buffer, static_cast<std::size_t>(n));
  if (c->log_fd >= 0) {
    for (ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(c->log_fd, buffer + done, n - done);
      if (w < 0 && errno != EINTR) break;
      if (w > 0) done += w;
    }
  }
  return true;
}

// After the child exits, reads what its pipes hold without waiting for end of
// file (a grandchild may still hold them open).
void DrainExited(Capture* c) {
  if (!c->fd.valid()) return;
  ::fcntl(c->fd.get(), F_SETFL, ::fcntl(c->fd.get(), F_GETFL) | O_NONBLOCK);
  while (Drain(c)) {
  }
  c->fd.Reset();
}

int PidFd(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
#else
  return -1;
#endif
}

// Waits for the child while reading its captured streams and enforcing the
// timeout; blocks in poll, never spins. Returns true if it killed the child.
bool AwaitChild(pid_t pid, double timeout_s, Capture* out, Capture* err) {
  using Clock = std::chrono::steady_clock;
  const bool timed = timeout_s > 0.0;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(timeout_s));
  Fd pidfd(timed || out->fd.valid() || err->fd.valid() ? PidFd(pid) : -1);
  if (timed && !pidfd.valid()) {
    spdlog::warn("process: pidfd_open failed ({}); no timeout enforced",
                 std::strerror(errno));
  }
  bool killed = false;
  while (true) {
    pollfd fds[3];
    Capture* of[3] = {nullptr, nullptr, nullptr};
    nfds_t n = 0;
    for (Capture* c : {out, err}) {
      if (c->fd.valid()) {
        of[n] = c;
        fds[n++] = {c->fd.get(), POLLIN, 0};
      }
    }
    const nfds_t pid_index = n;
    if (pidfd.valid()) fds[n++] = {pidfd.get(), POLLIN, 0};
    if (n == 0) break;
    int wait_ms = -1;
    if (timed && pidfd.valid() && !killed) {
      const double left =
          std::chrono::duration<double>(deadline - Clock::now()).count();
      wait_ms = static_cast<int>(std::ceil(std::max(0.0, left) * 1000.0));
    }
    const int ready = ::poll(fds, n, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) break;
    if (ready == 0) {
      ::kill(pid, SIGKILL);
      killed = true;
      continue;
    }
    for (nfds_t i = 0; i < pid_index; ++i) {
      if (fds[i].revents != 0 && !Drain(of[i])) of[i]->fd.Reset();
    }
    if (pidfd.valid() && fds[pid_index].revents != 0) {
      DrainExited(out);
      DrainExited(err);
      break;
    }
  }
  return killed;
}

// Opens the log and the capture pipes and fills in the child's descriptors.
bool PrepareOutput(const ProcessOptions& options, ChildSetup* setup, Fd* log_fd,
                   Fd* out_write, Fd* err_write, Capture* out, Capture* err,
                   std::string* error) {
  if (!options.log_file.empty()) {
    const int flags = O_WRONLY | O_CREAT | O_CLOEXEC |
                      (options.append_log ? O_APPEND : O_TRUNC);
    log_fd->Reset(::open(options.log_file.c_str(), flags, 0644));
    if (!log_fd->valid()) {
      *error = "cannot write " + options.log_file.string();
      return false;
    }
  }
  setup->stdout_fd = setup->stderr_fd = log_fd->get();
  if (options.capture_stdout) {
    if (!MakePipe(&out->fd, out_write)) return false;
    setup->stdout_fd = out_write->get();
    out->log_fd = log_fd->get();
  }
  if (options.capture_stderr) {
    if (!MakePipe(&err->fd, err_write)) return false;
    setup->stderr_fd = err_write->get();
    err->log_fd = log_fd->get();
  }
  return true;
}

void SetExitStatus(int status, ProcessResult* result) {
  if (WIFEXITED(status)) result->exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result->signal = WTERMSIG(status);
}

}  // namespace

std::string ProcessResult::Describe() const {
  if (!started) return "could not start";
  if (timed_out) {
    char text[64];
    std::snprintf(text, sizeof(text), "timed out after %.1f s", wall_s);
    return text;
  }
  if (signal != 0) return "killed by signal " + std::to_string(signal);
  return "exit " + std::to_string(exit_code);
}

ProcessResult RunProcess(const ProcessOptions& options) {
  ProcessResult result;
  if (options.argv.empty()) {
    result.start_error = "no program given";
    return result;
  }
  ChildSetup setup;
  setup.program = options.argv[0].find('/') == std::string::npos
                      ? FindOnPath(options.argv[0]).string()
                      : options.argv[0];
  if (setup.program.empty()) {
    result.start_error = options.argv[0] + " not found on PATH";
    spdlog::error("cannot execute {}: not found on PATH", options.argv[0]);
    return result;
  }
  setup.argv = options.argv;
  setup.env = ChildEnvironment(options.environment);
  if (options.cpus > 0) {
    CPU_ZERO(&setup.cpus);
    for (int cpu : FirstAllowedCpus(options.cpus)) CPU_SET(cpu, &setup.cpus);
    setup.pin = true;
  }
  // The signal is sent when the forking thread ends; RunProcess keeps it
  // waiting until the child has exited.
  if (options.die_with_parent) setup.die_with = ::getpid();
  Fd log_fd, out_write, err_write;
  Capture out, err;
  out.text = &result.stdout_text;
  err.text = &result.stderr_text;
  if (!PrepareOutput(options, &setup, &log_fd, &out_write, &err_write, &out,
                     &err, &result.start_error)) {
    spdlog::error("process: {}", result.start_error);
    return result;
  }
  Fd null_fd(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  setup.null_fd = null_fd.get();
  Fd error_read, error_write;  // Closed by a successful exec.
  if (!MakePipe(&error_read, &error_write)) {
    result.start_error = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  setup.error_fd = error_write.get();
  const std::vector<char*> argv = CStrings(setup.argv);
  const std::vector<char*> envp = CStrings(setup.env);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) ExecChild(setup, argv.data(), envp.data());
  error_write.Reset();
  out_write.Reset();
  err_write.Reset();
  if (pid < 0) {
    result.start_error = std::string("fork: ") + std::strerror(errno);
    return result;
  }
  int exec_error = 0;
  ssize_t n = 0;
  do {
    n = ::read(error_read.get(), &exec_error, sizeof(exec_error));
  } while (n < 0 && errno == EINTR);
  const bool exec_failed = n == sizeof(exec_error);
  if (!exec_failed && options.on_start) options.on_start(pid);
  const bool killed =
      !exec_failed && AwaitChild(pid, options.timeout_s, &out, &err);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (exec_failed) {
    result.start_error = std::strerror(exec_error);
    spdlog::error("cannot execute {}: {}", options.argv[0], result.start_error);
    return result;
  }
  result.started = true;
  result.timed_out = killed;
  SetExitStatus(status, &result);
  return result;
}

fs::path FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr || name.empty()) return {};
  std::stringstream in(path);
  std::string entry;
  while (std::getline(in, entry, ':')) {
    if (!entry.empty() && IsExecutable(fs::path(entry) / name)) {
      return fs::absolute(fs::path(entry) / name);
    }
  }
  return {};
}

fs::path FindTool(const std::string& name, const fs::path& dir) {
  if (!dir.empty()) {
    const fs::path p = fs::absolute(dir / name);
    return IsExecutable(p) ? p : fs::path();
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && IsExecutable(self.parent_path() / name)) {
    return self.parent_path() / name;
  }
  return FindOnPath(name);
}

}  // namespace vl
