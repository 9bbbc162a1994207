#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "evaluation/bench/executor.h"
#include "evaluation/bench/scenario.h"
#include "evaluation/bench/slurm.h"
#include "evaluation/results/run_result.h"
#include "localizer/base/progress.h"

namespace vl {

struct BenchOptions {
  std::filesystem::path out_dir = "out/bench";  // Results, cache, report.
  // Where vl-synth, vl-build and vl-localize are; empty = next to the running
  // executable, then PATH.
  std::filesystem::path tools_dir;
  bool rerun = false;  // Redo localizations that are done already.
  // Where jobs run: "local" (this machine, one at a time) or "slurm" (batch
  // jobs on a cluster sharing DIR's filesystem; slurm.h).
  std::string executor = "local";
  // Pick up after an earlier vl-bench on DIR died: finished jobs are never
  // run again (their records say so, with or without this), and with Slurm
  // the jobs it left queued or running are waited for, not submitted again.
  bool resume = false;
  SlurmOptions slurm;         // With executor "slurm".
  ProgressCallback progress;  // Jobs done / total; may be empty.

  void Check() const;
};

// Runs every combination of the scenario: plans it into jobs (datasets,
// models, localizations, the peer's map and queries; plan.h), has `executor`
// run them and collects the outputs into results (collect.h), written
// atomically to DIR/results.json. Each job's output folder records its key
// (a hash of its command, tool and inputs; jobs.h), so generated datasets
// (DIR/cache/datasets/), built models (DIR/cache/models/), the peer's maps
// (DIR/cache/peer/) and localizations (DIR/runs/<id>/) are reused until what
// made them changes. A tool that fails marks its runs failed (with the
// reason and log file); only unusable options or an unwritable DIR throw.
ScenarioResult RunScenario(const Scenario& scenario,
                           const BenchOptions& options, Executor& executor);
// The same with the executor options.executor names, reporting to
// options.progress.
ScenarioResult RunScenario(const Scenario& scenario,
                           const BenchOptions& options);

// The executor options.executor names, for DIR = options.out_dir.
std::unique_ptr<Executor> MakeExecutor(const BenchOptions& options);

}  // namespace vl
