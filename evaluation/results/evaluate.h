#pragma once

#include <filesystem>
#include <optional>

#include "evaluation/metrics/live.h"
#include "evaluation/metrics/timing.h"
#include "evaluation/metrics/trajectory_evaluation.h"
#include "evaluation/results/run_result.h"
#include "evaluation/scoring/scoring.h"
#include "evaluation/scoring/trajectory_files.h"

namespace vl {

// What a run folder's outputs score against ground truth.
struct RunEvaluation {
  ErrorSummary errors;                  // The filtered trajectory.
  std::optional<ErrorSummary> raw;      // The diagnostics' raw_* poses.
  std::optional<TimingSummary> timing;  // timing.json.
  // Real-time runs: the published poses (frames.csv published_t, pub_*)
  // scored live at the ground truth's times.
  std::optional<LiveSummary> live;
  // trajectory, errors_csv, raw_errors_csv, diagnostics, timing_file
  // relative to the run folder; ground_truth absolute.
  RunFiles files;
};

// Scores the outputs of one localization in `run_dir` (trajectory.txt, and
// when present frames.csv with raw_* columns and timing.json; for a real-time
// run, the live score of frames.csv's published poses) against the
// TUM `ground_truth`, and writes the per-frame errors beside them
// (errors.csv, errors_raw.csv: t, gt_x..z, est_x..z, position_m,
// rotation_deg). A missing trajectory scores as no poses. vl-bench's runs,
// leave-one-out merges and the peer's go through it, and so through
// EvaluateTrajectory, vl-eval's evaluator. Throws FileError for unreadable or
// malformed files. `live` scores the published poses.
RunEvaluation EvaluateRun(const std::filesystem::path& ground_truth,
                          const std::filesystem::path& run_dir,
                          const TrajectoryEvaluationOptions& options,
                          const LiveOptions& live = LiveOptions());

// Scores another system's trajectory file (any format vl-eval reads) against
// the TUM `ground_truth` as EvaluateRun scores vl's, writing its per-frame
// errors to `errors_csv`. Throws FileError / ConfigError for an unreadable
// file or one whose poses cannot pair with the ground truth's (names against
// times).
ErrorSummary EvaluateTrajectoryFile(const std::filesystem::path& ground_truth,
                                    const TrajectoryFile& estimate,
                                    const TrajectoryEvaluationOptions& options,
                                    const std::filesystem::path& errors_csv);

// vl-eval --report: each scored estimate as a run of results.json (id and
// query its name made file-name safe, dataset the ground truth's file stem),
// its per-frame errors written to DIR/<id>-errors.csv, so that vl-bench's
// report renders vl-eval's figures. Throws FileError if DIR cannot be
// written.
ScenarioResult ScoringResults(const ScoringResult& scored,
                              const ErrorMetricsOptions& recall,
                              const std::filesystem::path& dir);

}  // namespace vl
