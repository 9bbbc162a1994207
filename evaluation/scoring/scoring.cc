#include "evaluation/scoring/scoring.h"

#include <cstdio>
#include <map>

#include "localizer/base/error.h"

namespace vl {
namespace {

using json = nlohmann::json;

std::string AlignmentName(TrajectoryAlignment align) {
  switch (align) {
    case TrajectoryAlignment::kNone:
      return "none";
    case TrajectoryAlignment::kSe3:
      return "se3";
    case TrajectoryAlignment::kSim3:
      return "sim3";
  }
  return "none";
}

std::string DeltaUnitName(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames:
      return "f";
    case DeltaUnit::kMetres:
      return "m";
    case DeltaUnit::kSeconds:
      return "s";
  }
  return "f";
}

// evo's statistics (and a few percentiles); null for an empty sample.
json StatsJson(const SummaryStats& s) {
  if (s.count == 0) return nullptr;
  return {{"rmse", s.rmse},  {"mean", s.mean}, {"median", s.median},
          {"std", s.std},    {"min", s.min},   {"max", s.max},
          {"sse", s.sse},    {"p90", s.p90},   {"p95", s.p95},
          {"count", s.count}};
}

json RelativeJson(const RelativeErrorSummary& rpe,
                  const TrajectoryEvaluationOptions& options) {
  json j = StatsJson(rpe.translation_m);
  if (j.is_null()) j = json::object();
  j["delta"] = options.delta;
  j["delta_unit"] = DeltaUnitName(options.delta_unit);
  j["pairs"] = rpe.errors.size();
  j["rotation_deg"] = StatsJson(rpe.rotation_deg);
  j["translation_per_m"] = rpe.translation_per_m;
  j["rotation_deg_per_m"] = rpe.rotation_deg_per_m;
  j["translation_per_s"] = rpe.translation_per_s;
  j["rotation_deg_per_s"] = rpe.rotation_deg_per_s;
  return j;
}

json AlignmentJson(const TrajectoryEvaluation& e) {
  const Sim3d& a = e.gt_from_estimate;
  const Eigen::Matrix3d r = a.rotation.toRotationMatrix();
  json rotation = json::array();
  for (int row = 0; row < 3; ++row) {
    rotation.push_back({r(row, 0), r(row, 1), r(row, 2)});
  }
  return {{"method", AlignmentName(e.align)},
          {"scale", a.scale},
          {"rotation", rotation},
          {"translation",
           {a.translation.x(), a.translation.y(), a.translation.z()}}};
}

json RecallJson(const TrajectoryEvaluation& e,
                const ErrorMetricsOptions& options) {
  json bins = json::array();
  for (std::size_t i = 0; i < options.bins.size(); ++i) {
    bins.push_back({{"position_m", options.bins[i].position_m},
                    {"rotation_deg", options.bins[i].rotation_deg},
                    {"fraction", e.within_bin[i]}});
  }
  json thresholds = json::array();
  for (std::size_t i = 0; i < options.position_thresholds_m.size(); ++i) {
    thresholds.push_back({{"position_m", options.position_thresholds_m[i]},
                          {"fraction", e.within_m[i]}});
  }
  return {{"bins", bins}, {"within_m", thresholds}};
}

json EstimateJson(const ScoredEstimate& s,
                  const TrajectoryEvaluationOptions& options) {
  const TrajectoryEvaluation& e = s.evaluation;
  json j = {{"name", s.name},
            {"file", s.file.string()},
            {"status", e.ok() ? "ok" : e.message},
            {"gt_poses", e.gt_poses},
            {"estimate_poses", e.estimate_poses},
            {"matched", e.pairs.size()}};
  if (!e.ok()) return j;
  j["coverage"] = e.coverage;
  j["ape"] = StatsJson(e.ape_m);
  j["ape_rotation_deg"] = StatsJson(e.ape_rotation_deg);
  j["rpe"] = RelativeJson(e.rpe, options);
  if (e.rpe_aligned) j["rpe_aligned"] = RelativeJson(*e.rpe_aligned, options);
  j["jitter"] = {{"translation_m", StatsJson(e.jitter_m)},
                 {"rotation_deg", StatsJson(e.jitter_deg)}};
  j["recall"] = RecallJson(e, options.recall);
  j["alignment"] = AlignmentJson(e);
  return j;
}

// Each estimate's name: its file's stem, or its path where stems repeat.
std::vector<std::string> EstimateNames(
    const std::vector<TrajectoryFile>& files) {
  std::map<std::string, int> stems;
  for (const TrajectoryFile& f : files) ++stems[f.path.stem().string()];
  std::vector<std::string> names;
  for (const TrajectoryFile& f : files) {
    const std::string stem = f.path.stem().string();
    names.push_back(stems[stem] > 1 ? f.path.string() : stem);
  }
  return names;
}

std::optional<Sim3d> FitOnFiles(
    const std::pair<TrajectoryFile, TrajectoryFile>& files,
    const TrajectoryEvaluationOptions& options) {
  const LoadedTrajectory gt = ReadTrajectoryFile(files.first);
  const LoadedTrajectory est = ReadTrajectoryFile(files.second);
  TrajectoryEvaluationOptions fit = options;
  fit.key = PairingKey(gt.key, est.key, files.second.path);
  std::string why;
  const std::optional<Sim3d> alignment =
      FitAlignment(gt.poses, est.poses, fit, &why);
  if (!alignment) {
    throw ConfigError("alignment from " + files.first.path.string() + " and " +
                      files.second.path.string() + ": " + why);
  }
  return alignment;
}

}  // namespace

void ScoringRequest::Check() const {
  options.Check();
  CheckOption(!ground_truth.path.empty(), "scoring needs a ground truth");
  CheckOption(!estimates.empty(), "scoring needs at least one estimate");
  CheckOption(!align_with || options.align != TrajectoryAlignment::kNone,
              "an alignment from other files needs an alignment method "
              "(se3 or sim3)");
}

ScoringResult ScoreTrajectories(const ScoringRequest& request) {
  request.Check();
  ScoringResult result;
  result.ground_truth = request.ground_truth.path;
  const LoadedTrajectory gt = ReadTrajectoryFile(request.ground_truth);
  const std::optional<Sim3d> alignment =
      request.align_with ? FitOnFiles(*request.align_with, request.options)
                         : std::nullopt;
  const std::vector<std::string> names = EstimateNames(request.estimates);
  for (std::size_t i = 0; i < request.estimates.size(); ++i) {
    const TrajectoryFile& file = request.estimates[i];
    const LoadedTrajectory est = ReadTrajectoryFile(file);
    ScoredEstimate scored;
    scored.file = file.path;
    scored.name = names[i];
    TrajectoryEvaluationOptions options = request.options;
    options.key = scored.key = PairingKey(gt.key, est.key, file.path);
    scored.evaluation =
        EvaluateTrajectory(gt.poses, est.poses, options, alignment);
    result.estimates.push_back(std::move(scored));
  }
  return result;
}

json ScoringJson(const ScoringResult& result,
                 const TrajectoryEvaluationOptions& options) {
  json estimates = json::array();
  for (const ScoredEstimate& s : result.estimates) {
    estimates.push_back(EstimateJson(s, options));
  }
  return {{"ground_truth", result.ground_truth.string()},
          {"options",
           {{"max_dt_s", options.max_dt_s},
            {"interpolate", options.interpolate},
            {"align", AlignmentName(options.align)},
            {"align_first_n", options.align_first_n},
            {"delta", options.delta},
            {"delta_unit", DeltaUnitName(options.delta_unit)}}},
          {"estimates", estimates}};
}

std::string ScoringTable(const ScoringResult& result) {
  std::string table =
      "estimate                 matched   APE rmse   mean     median   std "
      "     max      RPE rmse  jitter med  scale\n";
  char row[512];
  for (const ScoredEstimate& s : result.estimates) {
    const TrajectoryEvaluation& e = s.evaluation;
    if (!e.ok()) {
      std::snprintf(row, sizeof(row), "%-24s %s\n", s.name.c_str(),
                    e.message.c_str());
    } else {
      std::snprintf(row, sizeof(row),
                    "%-24s %7zu  %9.6f %8.6f %8.6f %8.6f %8.6f  %9.6f  %9.6f  "
                    "%.6f\n",
                    s.name.c_str(), e.pairs.size(), e.ape_m.rmse, e.ape_m.mean,
                    e.ape_m.median, e.ape_m.std, e.ape_m.max,
                    e.rpe.translation_m.rmse, e.jitter_m.median,
                    e.gt_from_estimate.scale);
    }
    table += row;
  }
  return table;
}

}  // namespace vl
