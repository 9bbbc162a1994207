#include "localizer/base/tool_main.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>

#include <spdlog/spdlog.h>

#include "localizer/base/error.h"

namespace vl {

int RunTool(const std::string& tool_name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: usage error: %s\n", tool_name.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool_name.c_str(), e.what());
    return 1;
  }
}

void SetLogLevel(const std::string& level) {
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
}

ProgressCallback ConsoleProgress() {
  const bool tty = ::isatty(STDERR_FILENO);
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [tty, last](const Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    const bool final = p.total > 0 && p.done >= p.total;
    if (!tty && !final && now - *last < std::chrono::seconds(5)) return;
    *last = now;
    const int eta = static_cast<int>(p.eta_s + 0.5);
    if (p.total > 0) {
      std::fprintf(stderr, "%s%s: %ld/%ld (%.1f/s, ETA %d:%02d)%s",
                   tty ? "\r\033[K" : "", p.stage.c_str(), p.done, p.total,
                   p.rate, eta / 60, eta % 60, (tty && !final) ? "" : "\n");
    } else {
      std::fprintf(stderr, "%s%s: %ld (%.1f/s)%s", tty ? "\r\033[K" : "",
                   p.stage.c_str(), p.done, p.rate, tty ? "" : "\n");
    }
    std::fflush(stderr);
  };
}

}  // namespace vl
