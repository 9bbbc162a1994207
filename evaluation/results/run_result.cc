#include "evaluation/results/run_result.h"

#include <sstream>

namespace vl {

std::string CompressionName(const Compression& compression) {
  return "mf" + std::to_string(compression.min_frames) + "-" +
         compression.descriptors;
}

std::string SettingLabel(const RunSettings& settings) {
  return CompressionName(settings.compression) + " c" +
         std::to_string(settings.cores) + " " + settings.mode +
         (settings.gate.empty() ? "" : " " + settings.gate);
}

std::string FormatThreshold(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::optional<double> ErrorSummary::Within(double threshold_m) const {
  for (const ThresholdFraction& w : within) {
    if (w.threshold_m == threshold_m) return w.fraction;
  }
  return std::nullopt;
}

std::optional<double> ErrorSummary::InBin(const AccuracyBin& bin) const {
  for (const BinFraction& b : bins) {
    if (b.bin.position_m == bin.position_m &&
        b.bin.rotation_deg == bin.rotation_deg) {
      return b.fraction;
    }
  }
  return std::nullopt;
}

ErrorSummary SummarizeEvaluation(const TrajectoryEvaluation& evaluation,
                                 const ErrorMetricsOptions& options) {
  ErrorSummary s;
  s.position_m = evaluation.ape_m;
  s.rotation_deg = evaluation.ape_rotation_deg;
  s.coverage = evaluation.coverage;
  s.gt_frames = evaluation.gt_poses;
  s.matched_frames = static_cast<int>(evaluation.pairs.size());
  for (std::size_t i = 0; i < evaluation.within_m.size(); ++i) {
    s.within.push_back(
        {options.position_thresholds_m[i], evaluation.within_m[i]});
  }
  for (std::size_t i = 0; i < evaluation.within_bin.size(); ++i) {
    s.bins.push_back({options.bins[i], evaluation.within_bin[i]});
  }
  const RelativeErrorSummary& rpe = evaluation.rpe;
  s.motion = MotionErrors{rpe.translation_m,     rpe.rotation_deg,
                          rpe.translation_per_m, rpe.rotation_deg_per_m,
                          rpe.translation_per_s, rpe.rotation_deg_per_s,
                          evaluation.jitter_m,   evaluation.jitter_deg};
  return s;
}

ErrorMetricsOptions ScoringOptions(const ScenarioResult& results) {
  for (const RunResult& run : results.runs) {
    if (!run.errors) continue;
    ErrorMetricsOptions options;
    options.position_thresholds_m.clear();
    options.bins.clear();
    for (const ThresholdFraction& w : run.errors->within) {
      options.position_thresholds_m.push_back(w.threshold_m);
    }
    for (const BinFraction& b : run.errors->bins) options.bins.push_back(b.bin);
    return options;
  }
  return ErrorMetricsOptions();
}

}  // namespace vl
