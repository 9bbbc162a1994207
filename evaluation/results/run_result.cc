#include "evaluation/results/run_result.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>

namespace vl {

std::string CompressionName(const Compression& compression) {
  return "mf" + std::to_string(compression.min_frames) + "-" +
         compression.descriptors;
}

std::string SettingLabel(const RunSettings& settings) {
  std::string label = CompressionName(settings.compression) + " c" +
                      std::to_string(settings.cores) + " " + settings.mode;
  if (!settings.gate.empty()) label += " " + settings.gate;
  if (settings.slowdown != 1.0)
    label += " x" + FormatThreshold(settings.slowdown);
  if (!settings.publish.empty()) label += " " + settings.publish;
  return label;
}

bool SameSetting(const RunSettings& a, const RunSettings& b) {
  return a.compression.min_frames == b.compression.min_frames &&
         a.compression.descriptors == b.compression.descriptors &&
         a.cores == b.cores && a.mode == b.mode && a.gate == b.gate &&
         a.slowdown == b.slowdown && a.publish == b.publish &&
         a.build.frame_step == b.build.frame_step &&
         a.build.window == b.build.window && a.build.align == b.build.align &&
         a.leave_one_out == b.leave_one_out;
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

std::vector<std::vector<const RunResult*>> RepeatGroups(
    const std::vector<const RunResult*>& runs) {
  std::vector<std::vector<const RunResult*>> groups;
  for (const RunResult* run : runs) {
    const auto same = [run](const std::vector<const RunResult*>& g) {
      return g[0]->dataset == run->dataset && g[0]->query == run->query &&
             SameSetting(g[0]->settings, run->settings);
    };
    const auto it = std::find_if(groups.begin(), groups.end(), same);
    if (it == groups.end()) {
      groups.push_back({run});
    } else {
      it->push_back(run);
    }
  }
  return groups;
}

namespace {

PeerRepeat BriefOf(const PeerResult& run) {
  PeerRepeat r;
  r.seed = run.seed;
  r.status = run.status;
  r.error = run.error;
  r.alignment_rms_m = run.alignment_rms_m;
  if (run.errors) {
    r.median_m = run.errors->position_m.median;
    r.p95_m = run.errors->position_m.p95;
    r.coverage = run.errors->coverage;
  }
  return r;
}

// Sort key: a failed run, or one without errors, ranks after every other.
double RankOf(const PeerResult& run) {
  const bool scored = run.status == RunStatus::kOk && run.errors;
  return scored ? run.errors->position_m.median
                : std::numeric_limits<double>::infinity();
}

}  // namespace

PeerResult MedianPeerRun(const std::vector<PeerResult>& runs) {
  if (runs.empty()) return PeerResult{};
  if (runs.size() == 1) return runs.front();
  std::vector<std::size_t> order(runs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&runs](std::size_t a, std::size_t b) {
                     return RankOf(runs[a]) < RankOf(runs[b]);
                   });
  PeerResult median = runs[order[(order.size() - 1) / 2]];
  median.repeats.clear();
  for (const PeerResult& run : runs) median.repeats.push_back(BriefOf(run));
  return median;
}

}  // namespace vl
