#include "localizer/base/process.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "localizer/base/cpu_affinity.h"
#include "localizer/base/file_util.h"
#include "tests/localizer/base/orphans.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

ProcessResult Shell(const std::string& script, ProcessOptions options = {}) {
  options.argv = {"sh", "-c", script};
  return RunProcess(options);
}

TEST(Process, ExitCodes) {
  const ProcessResult ok = Shell("exit 0");
  EXPECT_TRUE(ok.started);
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.Describe(), "exit 0");
  const ProcessResult failed = Shell("exit 3");
  EXPECT_TRUE(failed.started);
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.exit_code, 3);
  EXPECT_EQ(failed.signal, 0);
  EXPECT_EQ(failed.Describe(), "exit 3");
}

TEST(Process, Signals) {
  const ProcessResult r = Shell("kill -TERM $$");
  EXPECT_TRUE(r.started);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.signal, SIGTERM);
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.Describe(), "killed by signal " + std::to_string(SIGTERM));
}

// The pid handed to on_start is the running child's: signalling it ends it.
TEST(Process, HandsOutTheChildsPid) {
  ProcessOptions options;
  options.argv = {"sleep", "30"};
  int seen = 0;
  options.on_start = [&](int pid) {
    seen = pid;
    ::kill(pid, SIGTERM);
  };
  const ProcessResult r = RunProcess(options);
  EXPECT_GT(seen, 0);
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.signal, SIGTERM);
  options.argv = {"/nonexistent/program"};
  seen = 0;
  EXPECT_FALSE(RunProcess(options).started);
  EXPECT_EQ(seen, 0);  // Not called for a program that never ran.
}

// A helper process runs `sleep 30` through RunProcess and is then killed
// (SIGKILL); returns the signal that ended the orphaned sleep, 0 if it still
// ran half a second later.
int SignalOfOrphanedSleep(bool die_with_parent) {
  testing::OrphanCatcher catcher;
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t helper = ::fork();
  if (helper == 0) {
    ProcessOptions options;
    options.argv = {"sleep", "30"};
    options.die_with_parent = die_with_parent;
    options.on_start = [&](int pid) {
      [[maybe_unused]] ssize_t n = ::write(fds[1], &pid, sizeof(pid));
    };
    RunProcess(options);
    ::_exit(0);
  }
  int sleep_pid = 0;
  const bool started = ::read(fds[0], &sleep_pid, sizeof(sleep_pid)) ==
                       static_cast<ssize_t>(sizeof(sleep_pid));
  ::close(fds[0]);
  ::close(fds[1]);
  ::kill(helper, SIGKILL);
  ::waitpid(helper, nullptr, 0);
  return started ? testing::OrphanCatcher::SignalThatEnds(
                       sleep_pid, std::chrono::milliseconds(500))
                 : -1;
}

TEST(Process, AChildDiesWithItsParentUnlessTold) {
  EXPECT_EQ(SignalOfOrphanedSleep(true), SIGKILL);
  EXPECT_EQ(SignalOfOrphanedSleep(false), 0);
}

TEST(Process, TimeoutKillsTheChild) {
  ProcessOptions options;
  options.timeout_s = 0.2;
  options.capture_stdout = true;
  const ProcessResult r = Shell("echo started; exec sleep 30", options);
  EXPECT_TRUE(r.started);
  EXPECT_TRUE(r.timed_out);
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.stdout_text, "started\n");
  EXPECT_EQ(r.Describe().rfind("timed out after ", 0), 0u) << r.Describe();
  options.capture_stdout = false;
  const ProcessResult uncaptured = Shell("exec sleep 30", options);
  EXPECT_TRUE(uncaptured.timed_out);
  EXPECT_EQ(uncaptured.signal, SIGKILL);
  options.timeout_s = 30;
  const ProcessResult in_time = Shell("exit 2", options);
  EXPECT_FALSE(in_time.timed_out);
  EXPECT_EQ(in_time.exit_code, 2);
}

TEST(Process, CapturesStdoutAndStderrApart) {
  ProcessOptions options;
  options.capture_stdout = true;
  options.capture_stderr = true;
  const ProcessResult r = Shell("echo out; echo err >&2; echo more", options);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.stdout_text, "out\nmore\n");
  EXPECT_EQ(r.stderr_text, "err\n");
  // More than a pipe holds, so the child blocks unless the parent reads.
  const ProcessResult big = Shell("head -c 1000000 /dev/zero", options);
  EXPECT_TRUE(big.ok());
  EXPECT_EQ(big.stdout_text.size(), 1000000u);
}

TEST(Process, LogsToAFileAndTeesCapturedOutput) {
  const fs::path dir = testing_util::TempDir("vl_process");
  ProcessOptions options;
  options.log_file = dir / "log.txt";
  EXPECT_TRUE(Shell("echo one; echo two >&2", options).ok());
  EXPECT_EQ(ReadFile(options.log_file), "one\ntwo\n");
  EXPECT_TRUE(Shell("echo three", options).ok());
  EXPECT_EQ(ReadFile(options.log_file), "three\n");
  options.append_log = true;
  options.capture_stdout = true;
  const ProcessResult r = Shell("echo four", options);
  EXPECT_EQ(r.stdout_text, "four\n");
  EXPECT_EQ(ReadFile(options.log_file), "three\nfour\n");
  options.log_file = dir / "missing" / "log.txt";
  const ProcessResult unwritable = Shell("exit 0", options);
  EXPECT_FALSE(unwritable.started);
  EXPECT_NE(unwritable.start_error.find("log.txt"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Process, PinsTheChildToTheFirstCpus) {
  ProcessOptions options;
  options.cpus = 1;
  options.capture_stdout = true;
  const ProcessResult r =
      Shell("grep Cpus_allowed_list /proc/self/status", options);
  ASSERT_TRUE(r.ok());
  const std::string first = std::to_string(AllowedCpus().front());
  EXPECT_EQ(r.stdout_text, "Cpus_allowed_list:\t" + first + "\n");
}

TEST(Process, SetsTheEnvironment) {
  ProcessOptions options;
  options.capture_stdout = true;
  options.environment = {"VL_PROCESS_TEST=set", "HOME=/nowhere"};
  const ProcessResult r = Shell("echo $VL_PROCESS_TEST $HOME", options);
  EXPECT_EQ(r.stdout_text, "set /nowhere\n");
}

TEST(Process, ReportsProgramsThatCannotStart) {
  const fs::path dir = testing_util::TempDir("vl_process");
  ProcessOptions options;
  options.argv = {(dir / "missing").string()};
  ProcessResult r = RunProcess(options);
  EXPECT_FALSE(r.started);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.start_error.empty());
  EXPECT_EQ(r.Describe(), "could not start");
  options.argv = {"vl-no-such-program-on-path"};
  r = RunProcess(options);
  EXPECT_FALSE(r.started);
  EXPECT_NE(r.start_error.find("not found on PATH"), std::string::npos);
  options.argv = {};
  EXPECT_FALSE(RunProcess(options).started);
  fs::remove_all(dir);
}

TEST(Process, FindsTools) {
  const fs::path dir = testing_util::TempDir("vl_process");
  EXPECT_EQ(FindTool("sh", dir), fs::path());
  EXPECT_FALSE(FindTool("sh", "").empty());
  EXPECT_FALSE(FindOnPath("sh").empty());
  EXPECT_TRUE(FindOnPath("vl-no-such-program-on-path").empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
