#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evaluation/metrics/trajectory_evaluation.h"
#include "evaluation/scoring/trajectory_files.h"

namespace vl {

// Scoring trajectory files against a ground truth: what vl-eval does.

struct ScoringRequest {
  TrajectoryFile ground_truth;
  std::vector<TrajectoryFile> estimates;
  // Fit the alignment on this (ground truth, estimate) pair of files instead
  // of each estimate's own pairs, and apply it to every estimate.
  std::optional<std::pair<TrajectoryFile, TrajectoryFile>> align_with;
  TrajectoryEvaluationOptions
      options;  // key is set per estimate from the files.

  void Check() const;
};

struct ScoredEstimate {
  std::filesystem::path file;
  std::string name;  // The file's stem; its path when stems repeat.
  PoseKey key = PoseKey::kTime;
  TrajectoryEvaluation evaluation;
};

struct ScoringResult {
  std::filesystem::path ground_truth;
  std::vector<ScoredEstimate> estimates;
};

// Reads the files and evaluates each estimate (EvaluateTrajectory). Throws
// FileError / ConfigError for unreadable or unpairable files and for an
// alignment that cannot be fitted on `align_with`; an estimate that does not
// pair or align is a status in its evaluation.
ScoringResult ScoreTrajectories(const ScoringRequest& request);

// vl-eval --json (docs/evaluation.md): the options and, per estimate, name,
// matched, ape, rpe, jitter, recall and alignment.
nlohmann::json ScoringJson(const ScoringResult& result,
                           const TrajectoryEvaluationOptions& options);

// A plain-text table of the main figures, one row per estimate.
std::string ScoringTable(const ScoringResult& result);

}  // namespace vl
