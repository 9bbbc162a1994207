#include "evaluation/results/metric_table.h"

#include <algorithm>

namespace vl {
namespace {

using Value = std::function<std::optional<double>(const RunResult&)>;

// A statistic of the run's filtered (or, with `raw`, unfiltered) errors.
Value Errors(double (*field)(const ErrorSummary&), bool raw = false) {
  return [field, raw](const RunResult& run) -> std::optional<double> {
    const std::optional<ErrorSummary>& e = raw ? run.raw : run.errors;
    if (!e) return std::nullopt;
    return field(*e);
  };
}

// A figure of the run's motion errors (RPE, jitter), if it has them.
Value Motion(double (*field)(const MotionErrors&)) {
  return [field](const RunResult& run) -> std::optional<double> {
    if (!run.errors || !run.errors->motion) return std::nullopt;
    return field(*run.errors->motion);
  };
}

Value PeerRatioOf(std::optional<double> PeerRatio::*field) {
  return [field](const RunResult& run) -> std::optional<double> {
    if (!run.peer_ratio) return std::nullopt;
    return (*run.peer_ratio).*field;
  };
}

// "0.25" -> "0_25": a threshold as part of a key.
std::string KeyPart(double value) {
  std::string text = FormatThreshold(value);
  std::replace(text.begin(), text.end(), '.', '_');
  return text;
}

MetricDefinition Metre(std::string key, std::string label, Value value,
                       bool summary = true, bool delta = false) {
  return {std::move(key),
          std::move(label),
          MetricUnit::kMetres,
          MetricBound::kUpper,
          3,
          summary,
          delta,
          std::move(value)};
}

MetricDefinition Rate(std::string key, std::string label, Value value,
                      bool summary = false) {
  return {std::move(key),
          std::move(label),
          MetricUnit::kRate,
          MetricBound::kUpper,
          4,
          summary,
          false,
          std::move(value)};
}

// RPE of consecutive poses and frame-to-frame jitter (docs/evaluation.md).
void AddMotion(MetricTable* table) {
  using M = const MotionErrors&;
  table->push_back(Metre("rpe_median_m", "rpe median m",
                         Motion([](M m) { return m.rpe_m.median; }), false));
  // Drift per metre and jitter are runs-table columns.
  table->push_back(Rate("rpe_m_per_m", "rpe m/m",
                        Motion([](M m) { return m.rpe_m_per_m; }), true));
  table->push_back(Rate("rpe_deg_per_m", "rpe deg/m",
                        Motion([](M m) { return m.rpe_deg_per_m; }), true));
  table->push_back(Rate("rpe_m_per_s", "rpe m/s",
                        Motion([](M m) { return m.rpe_m_per_s; })));
  table->push_back(Rate("rpe_deg_per_s", "rpe deg/s",
                        Motion([](M m) { return m.rpe_deg_per_s; })));
  table->push_back(Metre("jitter_median_m", "jitter median m",
                         Motion([](M m) { return m.jitter_m.median; })));
  table->push_back(Metre("jitter_p95_m", "jitter p95 m",
                         Motion([](M m) { return m.jitter_m.p95; }), false));
  table->push_back({"jitter_median_deg", "jitter median deg",
                    MetricUnit::kDegrees, MetricBound::kUpper, 3, false, false,
                    Motion([](M m) { return m.jitter_deg.median; })});
}

MetricDefinition Fraction(std::string key, std::string label, Value value,
                          bool delta = false) {
  return {std::move(key),
          std::move(label),
          MetricUnit::kFraction,
          MetricBound::kLower,
          3,
          true,
          delta,
          std::move(value)};
}

void AddThresholdsAndBins(const ErrorMetricsOptions& options,
                          MetricTable* table) {
  for (double t : options.position_thresholds_m) {
    table->push_back(Fraction(
        "within_" + KeyPart(t) + "m", "within " + FormatThreshold(t) + "m",
        [t](const RunResult& run) -> std::optional<double> {
          if (!run.errors) return std::nullopt;
          return run.errors->Within(t);
        }));
  }
  for (const AccuracyBin& b : options.bins) {
    table->push_back(Fraction(
        "bin_" + KeyPart(b.position_m) + "m_" + KeyPart(b.rotation_deg) + "deg",
        FormatThreshold(b.position_m) + "m/" + FormatThreshold(b.rotation_deg) +
            "deg",
        [b](const RunResult& run) -> std::optional<double> {
          if (!run.errors) return std::nullopt;
          return run.errors->InBin(b);
        }));
  }
}

}  // namespace

MetricTable RunMetricTable(const ErrorMetricsOptions& options) {
  using E = const ErrorSummary&;
  MetricTable t = {
      Metre("median_m", "median m",
            Errors([](E e) { return e.position_m.median; }), true, true),
      Metre("p68_m", "p68 m", Errors([](E e) { return e.position_m.p68; })),
      Metre("p90_m", "p90 m", Errors([](E e) { return e.position_m.p90; })),
      Metre("p95_m", "p95 m", Errors([](E e) { return e.position_m.p95; }),
            true, true),
      Metre("max_m", "max m", Errors([](E e) { return e.position_m.max; })),
      Metre("rmse_m", "rmse m", Errors([](E e) { return e.position_m.rmse; }),
            true, true),
      {"rotation_median_deg", "rot median deg", MetricUnit::kDegrees,
       MetricBound::kUpper, 2, true, false,
       Errors([](E e) { return e.rotation_deg.median; })},
      {"rotation_p95_deg", "rot p95 deg", MetricUnit::kDegrees,
       MetricBound::kUpper, 2, true, false,
       Errors([](E e) { return e.rotation_deg.p95; })},
      Fraction("coverage", "coverage", Errors([](E e) { return e.coverage; }),
               true),
  };
  AddThresholdsAndBins(options, &t);
  AddMotion(&t);
  t.push_back(Metre("raw_median_m", "raw median m",
                    Errors([](E e) { return e.position_m.median; }, true),
                    false));
  t.push_back(Metre("raw_p95_m", "raw p95 m",
                    Errors([](E e) { return e.position_m.p95; }, true), false));
  t.push_back({"peer_median_ratio", "median ratio", MetricUnit::kRatio,
               MetricBound::kUpper, 2, false, false,
               PeerRatioOf(&PeerRatio::median)});
  t.push_back({"peer_time_ratio", "time ratio", MetricUnit::kRatio,
               MetricBound::kUpper, 3, false, false,
               PeerRatioOf(&PeerRatio::time_per_frame)});
  return t;
}

const MetricDefinition* FindMetric(const MetricTable& table,
                                   const std::string& key) {
  for (const MetricDefinition& m : table) {
    if (m.key == key) return &m;
  }
  return nullptr;
}

std::string UnitDescription(MetricUnit unit) {
  switch (unit) {
    case MetricUnit::kMetres:
      return "a number (metres)";
    case MetricUnit::kDegrees:
      return "a number (degrees)";
    case MetricUnit::kFraction:
      return "a fraction in [0, 1]";
    case MetricUnit::kRate:
      return "a number (per metre or per second travelled)";
    case MetricUnit::kRatio:
      break;
  }
  return "a number (vl / peer)";
}

}  // namespace vl
