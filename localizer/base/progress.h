#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace vl {

// Progress of a long job, reported by libraries through a callback; only tools
// print it (see ConsoleProgress in tool_main.h).
struct Progress {
  std::string stage;   // What is being done, e.g. "render survey".
  long done = 0;       // Units finished.
  long total = 0;      // Units in all; 0 if unknown.
  double rate = 0.0;   // Units per second so far.
  double eta_s = 0.0;  // Estimated seconds left; 0 if unknown.
};

using ProgressCallback = std::function<void(const Progress&)>;

// Turns "n units done" into Progress reports at most every `interval`.
class ProgressMeter {
 public:
  ProgressMeter(
      std::string stage, long total, ProgressCallback callback,
      std::chrono::milliseconds interval = std::chrono::milliseconds(500));
  // Records `done` units so far; reports if the interval has passed or if done
  // reaches the total.
  void Update(long done);

 private:
  Progress Make(long done) const;

  std::string stage_;
  long total_;
  ProgressCallback callback_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_report_;
};

}  // namespace vl
