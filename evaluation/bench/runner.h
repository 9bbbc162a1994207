#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evaluation/bench/scenario.h"
#include "localizer/base/progress.h"

namespace vl {

// One localization run of the sweep.
struct RunSpec {
  std::string id;   // Unique, file-name safe; names DIR/runs/<id>/.
  int dataset = 0;  // Index into Scenario::datasets.
  std::string query;
  Compression compression;
  int cores = 2;
  std::string mode = "offline";
};

struct BenchOptions {
  std::filesystem::path out_dir = "out/bench";  // Results, cache, report.
  // Where vl-synth, vl-build and vl-localize are; empty = next to the running
  // executable, then PATH.
  std::filesystem::path tools_dir;
  bool rerun = false;         // Redo runs that have a result already.
  ProgressCallback progress;  // Runs done / total; may be empty.

  void Check() const;
};

// Runs every combination of the scenario, reusing generated datasets
// (DIR/cache/, keyed by their settings), built models (keyed by a hash of
// their inputs, settings and the vl-build executable) and finished runs
// (DIR/runs/<id>/result.json, reused while their model and the vl-localize
// executable are unchanged), one run at a time so timings never overlap. Writes
// DIR/results.json atomically and returns its content. A tool that fails marks
// its runs "failed" (with the reason and log file); only unusable options or an
// unwritable DIR throw.
nlohmann::json RunScenario(const Scenario& scenario,
                           const BenchOptions& options);

// Evaluates one run's outputs against ground truth (files under run_dir) into
// the run's result object: error statistics, coverage, fractions and bins,
// timing, and the per-frame error CSVs. Exposed for tests.
nlohmann::json EvaluateRun(const std::filesystem::path& ground_truth,
                           const std::filesystem::path& run_dir,
                           double max_dt_s);

// A stable 64-bit FNV-1a hash as 16 hex digits (cache keys).
std::string ContentHash(const std::string& bytes);

}  // namespace vl
