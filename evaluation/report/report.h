#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vl {

struct ReportOptions {
  // A baseline results.json (e.g. reports/baseline/results.json); every
  // figure shows its change against it. Empty = no comparison. When it is of
  // another scenario, NAME/results.json beside it is used for scenario NAME.
  std::filesystem::path baseline;
  // gnuplot program: a path, or a name looked up on PATH.
  std::string gnuplot = "gnuplot";

  void Check() const;
};

struct ReportOutput {
  std::filesystem::path html;         // DIR/report.html, self-contained.
  std::filesystem::path md;           // DIR/report.md; images in DIR/report/.
  int figures = 0;                    // Plots rendered.
  std::vector<std::string> warnings;  // Figures left out, and why.
};

// Renders results.json (as written by RunScenario into `dir`; the run files
// it names are relative to `dir`) into report.html and report.md: error CDFs
// per dataset and query (raw and filtered), trajectories, error and tracking
// over time, model statistics, storage and timing tables, each with the
// numbers behind it and the change against the baseline. Plots are drawn by
// gnuplot; a missing gnuplot or run file leaves the figure out with a
// warning. Throws FileError if `dir` cannot be written.
ReportOutput WriteReport(const nlohmann::json& results,
                         const std::filesystem::path& dir,
                         const ReportOptions& options);

}  // namespace vl
