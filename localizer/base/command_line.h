#pragma once

// For tools only: CLI11 is header-only and slow to compile, so libraries never
// include this.

#include <optional>

#include <CLI/CLI.hpp>

#include "localizer/base/error.h"

namespace vl {

// Parses argv into `app`. Returns an exit code when the tool should stop
// (--help was printed: 0); a malformed command line throws UsageError, which
// RunTool turns into exit 2.
inline std::optional<int> ParseCommandLine(CLI::App& app, int argc,
                                           char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    throw UsageError(e.what());
  }
  return std::nullopt;
}

}  // namespace vl
