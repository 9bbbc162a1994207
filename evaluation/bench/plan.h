#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/bench/job.h"
#include "evaluation/bench/jobs.h"
#include "evaluation/bench/leave_one_out.h"
#include "evaluation/bench/scenario.h"
#include "evaluation/results/run_result.h"
#include "localizer/dataset/manifest.h"

namespace vl {

// What planning a sweep needs: the scenario, its tools and the bench output
// folder (DIR, absolute).
struct PlanContext {
  const Scenario& scenario;
  const ToolSet& tools;
  std::filesystem::path bench_dir;
  bool rerun = false;  // Localizations run again even when done.
};

// A sweep is planned in two waves: the datasets first (vl-synth jobs), since
// their query lists and survey images decide the runs; then models, runs and
// the peer's jobs.
struct DatasetJobs {
  std::vector<Job> jobs;
  std::vector<int> job_of;          // Per scenario dataset: its job or -1.
  std::vector<std::string> errors;  // Per dataset: why it has no job.
};
DatasetJobs PlanDatasets(const PlanContext& context);

// A scenario dataset ready for planning: its manifest read, and for a
// leave-one-out dataset its folds written.
struct PreparedDataset {
  DatasetInput input;  // Manifest empty when it could not be prepared.
  std::string error;
  std::optional<DatasetManifest> contents;
  std::vector<LeaveOneOutFold> folds;  // Leave-one-out: one per image.
  std::vector<PreparedDataset> fold_datasets;
};
std::vector<PreparedDataset> PrepareDatasets(
    const PlanContext& context, const DatasetJobs& jobs,
    const std::vector<JobOutcome>& outcomes);

// A model of the sweep: one build job (leave-one-out: one per fold).
struct PlannedModel {
  int job = -1;      // -1 when it cannot be built (`error` says why).
  ModelInput input;  // model.vlm and the job's key.
  std::filesystem::path report;  // build.json.
  std::string error;
  std::vector<PlannedModel> folds;
};

// The peer's localization of one dataset's query, once per repeat
// (Scenario::peer_repeat), each on its own map.
struct PlannedPeer {
  struct Repeat {
    int job = -1;               // The query job.
    unsigned seed = 0;          // Of its map (PeerOptions::seed).
    std::filesystem::path dir;  // The query job's output.
  };
  std::vector<Repeat> repeats;  // Empty when none can run.
  std::string error;            // Why there are none.
};

// One run of the sweep, one result of results.json.
struct PlannedRun {
  std::string id;
  int dataset = 0;  // Index into Scenario::datasets.
  std::string query;
  RunSettings settings;
  int model = -1;     // Index into BenchPlan::models.
  std::string error;  // Why it cannot run; then it has no jobs.
  int localize_job = -1;
  // Leave-one-out: one localization per fold, -1 for a fold whose model
  // cannot be built.
  std::vector<int> fold_jobs;
  int peer = -1;    // Index into BenchPlan::peers, with a peer.
  std::string key;  // Of its localization job(s).
};

struct BenchPlan {
  std::vector<PreparedDataset> datasets;
  std::vector<PlannedModel> models;
  std::vector<PlannedPeer> peers;
  std::vector<PlannedRun> runs;
  std::vector<Job> jobs;  // In dependency order.
};

// Every combination of the sweep's axes, in a stable order (compression,
// then cores, then mode, then gate, then, for real-time runs, slowdown and
// `repeat` repeats). A new axis is one line here.
std::vector<RunSettings> ExpandSweep(const Sweep& sweep,
                                     const BuildSettings& build,
                                     bool leave_one_out, int repeat = 1);

// "street_same-day_mf0-all_c2_offline", "..._c1_realtime_x10_r2": unique per
// run, file-name safe.
std::string RunId(const std::string& dataset, const std::string& query,
                  const RunSettings& settings);

// Plans the models, runs and peer jobs of the prepared datasets.
BenchPlan PlanSweep(const PlanContext& context,
                    std::vector<PreparedDataset> datasets);

}  // namespace vl
