#pragma once

#include <functional>
#include <string>

#include "localizer/base/progress.h"

namespace vl {

// The one place where a tool's exceptions are caught, per
// docs/command_line.md's exit codes: 0 success, 2 usage error (UsageError), 1
// any other failure, with one line
// "<tool>: error: <message>" on stderr. `body` returns the exit code.
int RunTool(const std::string& tool_name, const std::function<int()>& body);

// Sets the log level of libraries' spdlog output ("info", "warn", "debug").
void SetLogLevel(const std::string& level);

// Prints progress on one stderr line: "stage: done/total (rate/s, ETA m:ss)".
// Overwrites the line on a terminal; prints every report on its own line
// otherwise (CI logs), at most every 5 s.
ProgressCallback ConsoleProgress();

}  // namespace vl
