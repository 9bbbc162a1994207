#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "evaluation/results/run_result.h"

namespace vl {

// results.json, the JSON form of a ScenarioResult, is read and written here
// and nowhere else:
//   {"schema_version": 2, "scenario", "scenario_file", "provenance": {commit,
//    date, machine}, "runs": [RUN...]}
// Each RUN keeps the keys outside readers use: "id", "dataset", "query",
// "setting", "settings" {min_frames, descriptors, cores, mode, frame_step,
// window, align[, leave_one_out]}, "status" ("ok" | "failed"), "error",
// the file paths ("manifest", "trajectory", "ground_truth", "errors_csv",
// "raw_errors_csv", "diagnostics", "timing_file", "log", "build_report"),
// the error summary ("position_error_m" and "rotation_error_deg" {count, mean,
// median, p68, p90, p95, max, rmse}, "coverage", "gt_frames",
// "matched_frames", "within_m" {"<metres>": fraction}, "bins" [{position_m,
// rotation_deg, fraction}]), "raw" (the same for the unfiltered poses),
// timing ("timing_ms" {stage: {count, mean, median, p95, max}},
// "poses_per_s", "latency_ms" {median, p95}, "frames", "frames_with_pose"),
// "build" (vl-build's report), "model_bytes", "wall_s", "key", "model_hash",
// "localizer_hash", "time_per_frame_ms", "peer", "peer_ratio", "methods"
// [{name, status, error, the error summary, median_ratio, coverage_ratio,
// trajectory, ground_truth, errors_csv}] and "folds"; the error summaries
// may hold "motion" (RPE and jitter).
// Schema 1 is the unversioned form (no "schema_version"; a per-run
// "version" and no "key"); it is read as well.
inline constexpr int kResultsSchemaVersion = 2;

nlohmann::json ToJson(const ScenarioResult& results);
nlohmann::json ToJson(const RunResult& run);
nlohmann::json ToJson(const PeerResult& peer);
nlohmann::json ToJson(const ErrorSummary& errors);

// The readers throw nlohmann::json::exception on a wrong type; the file
// readers below turn that into a FileError naming the file.
RunResult RunResultFromJson(const nlohmann::json& j);
PeerResult PeerResultFromJson(const nlohmann::json& j);
// The error summary held by `j`, if it has one ("position_error_m").
std::optional<ErrorSummary> ErrorSummaryFromJson(const nlohmann::json& j);

// Parses results.json text of this schema or an older one; `source` names
// it in errors. Throws FileError for malformed JSON, a wrong type or a
// schema_version newer than kResultsSchemaVersion.
ScenarioResult ParseScenarioResult(const std::string& text,
                                   const std::string& source);
ScenarioResult ReadScenarioResult(const std::filesystem::path& path);
// Writes atomically (with schema_version).
void WriteScenarioResult(const std::filesystem::path& path,
                         const ScenarioResult& results);

}  // namespace vl
