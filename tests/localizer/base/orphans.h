#pragma once

#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <thread>

// For tests of what happens to a process whose parent is killed: while an
// OrphanCatcher lives, this process is the subreaper of its descendants'
// orphans (PR_SET_CHILD_SUBREAPER), so it can wait for them.
namespace vl::testing {

class OrphanCatcher {
 public:
  OrphanCatcher() { ::prctl(PR_SET_CHILD_SUBREAPER, 1); }
  ~OrphanCatcher() { ::prctl(PR_SET_CHILD_SUBREAPER, 0); }
  OrphanCatcher(const OrphanCatcher&) = delete;
  OrphanCatcher& operator=(const OrphanCatcher&) = delete;

  // The signal that ended orphan `pid` within `wait`; 0 if it was still
  // running then (it is killed and reaped), -1 if it is not this process's
  // to wait for or exited by itself.
  static int SignalThatEnds(pid_t pid, std::chrono::milliseconds wait) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    int status = 0;
    pid_t done = 0;
    while ((done = ::waitpid(pid, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (done == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      return 0;
    }
    return done == pid && WIFSIGNALED(status) ? WTERMSIG(status) : -1;
  }
};

}  // namespace vl::testing
