#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "evaluation/results/run_result.h"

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
  std::filesystem::path html;  // DIR/report.html, self-contained.
  std::filesystem::path md;    // DIR/report.md; images in DIR/report/.
  int figures = 0;             // Plots rendered in report.html.
  int run_figures = 0;  // Plots in the run pages, DIR/report/runs/ID.html.
  std::vector<std::string> warnings;  // Figures left out, and why.
};

// Renders `results` (as RunScenario writes them into `dir`; the run files
// they name are relative to `dir`) into report.html and report.md: a table
// of every run (the metric table's columns), the peer and the other methods
// beside vl, per dataset and query the position and rotation error CDFs,
// recall against threshold and box plots per sweep setting, then model
// statistics, storage and timing, each with the numbers behind it
// (DIR/report/*.csv, *.dat) and the change against the baseline; and a
// self-contained page per finished run (DIR/report/runs/ID.html, linked from
// report.html) with its trajectory coloured by error, height and error over
// time and latency histogram. Each figure and table is its own function
// (figures.h, tables.h). Plots are drawn by gnuplot; a missing gnuplot or
// run file leaves the figure out with a warning. Throws FileError if `dir`
// cannot be written.
ReportOutput WriteReport(const ScenarioResult& results,
                         const std::filesystem::path& dir,
                         const ReportOptions& options);

}  // namespace vl
