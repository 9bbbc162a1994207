#include "evaluation/results/metric_table.h"

#include <algorithm>

#include "localizer/base/stats.h"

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

// A live (real-time) figure of the run.
Value Live(double (*field)(const LiveSummary&)) {
  return [field](const RunResult& run) -> std::optional<double> {
    if (!run.live) return std::nullopt;
    return field(*run.live);
  };
}

// A real-time figure of the run's timing.
Value Realtime(double (*field)(const TimingSummary&)) {
  return [field](const RunResult& run) -> std::optional<double> {
    if (!run.timing || !run.timing->realtime) return std::nullopt;
    return field(*run.timing);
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

// Live scoring and device-time figures of real-time runs
// (docs/realtime.md); absent offline. The report's feasibility table shows
// them (not the runs table).
void AddRealtime(MetricTable* table) {
  using L = const LiveSummary&;
  using T = const TimingSummary&;
  using U = MetricUnit;
  using B = MetricBound;
  const auto add = [table](std::string key, std::string label, U unit, B bound,
                           int digits, Value value) {
    table->push_back({std::move(key), std::move(label), unit, bound, digits,
                      false, false, std::move(value)});
  };
  add("live_median_m", "live median m", U::kMetres, B::kUpper, 3,
      Live([](L l) { return l.position_m.median; }));
  add("live_p95_m", "live p95 m", U::kMetres, B::kUpper, 3,
      Live([](L l) { return l.position_m.p95; }));
  add("availability", "availability", U::kFraction, B::kLower, 3,
      Live([](L l) { return l.availability; }));
  add("age_median_ms", "age median ms", U::kMilliseconds, B::kUpper, 0,
      Live([](L l) { return l.age_ms.median; }));
  add("age_p95_ms", "age p95 ms", U::kMilliseconds, B::kUpper, 0,
      Live([](L l) { return l.age_ms.p95; }));
  add("device_poses_per_s", "device poses/s", U::kPosesPerSecond, B::kLower, 1,
      Realtime([](T t) { return t.device_poses_per_s; }));
  add("latency_median_ms", "latency median ms", U::kMilliseconds, B::kUpper, 0,
      Realtime([](T t) { return t.latency_median_ms; }));
  add("late_matches_lost", "late matches lost", U::kFraction, B::kUpper, 3,
      Realtime([](T t) {
        return t.late_matches > 0
                   ? static_cast<double>(t.late_matches_discarded) /
                         t.late_matches
                   : 0.0;
      }));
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
  AddRealtime(&t);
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

std::optional<Spread> SpreadOf(const MetricDefinition& metric,
                               const std::vector<const RunResult*>& runs) {
  std::vector<double> values;
  for (const RunResult* run : runs) {
    if (const std::optional<double> v = metric.value(*run)) {
      values.push_back(*v);
    }
  }
  if (values.empty()) return std::nullopt;
  const auto [min, max] = std::minmax_element(values.begin(), values.end());
  return Spread{*min, Percentile(values, 0.5), *max};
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
    case MetricUnit::kMilliseconds:
      return "a number (milliseconds)";
    case MetricUnit::kPosesPerSecond:
      return "a number (poses per second)";
    case MetricUnit::kRatio:
      break;
  }
  return "a number (vl / peer)";
}

}  // namespace vl
