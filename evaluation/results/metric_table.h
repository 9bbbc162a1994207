#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/metrics/metrics.h"
#include "evaluation/results/run_result.h"

namespace vl {

enum class MetricUnit {
  kMetres,
  kDegrees,
  kFraction,
  kRatio,  // vl / peer.
  kRate,   // Metres or degrees per metre or second.
  kMilliseconds,
  kPosesPerSecond,
};

// Which side of an expectation's bound a figure must be on.
enum class MetricBound {
  kUpper,  // At most the bound (errors, ratios).
  kLower,  // At least the bound (fractions of frames).
};

// One figure of a run: what a scenario's `expect:` entry may bound (by key),
// what the gate checks and what the report's runs table shows (by label).
struct MetricDefinition {
  std::string key;    // expect: key and gate figure, e.g. "median_m".
  std::string label;  // Report column, e.g. "median m".
  MetricUnit unit = MetricUnit::kMetres;
  MetricBound bound = MetricBound::kUpper;
  int digits = 3;        // Decimals shown in reports.
  bool summary = false;  // A column of the report's runs table.
  bool delta = false;    // And a change-against-baseline column there.
  // The figure of a run; nullopt when the run has none (no peer, no raw
  // poses, a threshold it was not scored with).
  std::function<std::optional<double>(const RunResult&)> value;
};

using MetricTable = std::vector<MetricDefinition>;

// Every figure of a run, in report order. The position-threshold and bin
// entries are generated from `options` (keys within_0_25m, bin_0_25m_2deg;
// labels "within 0.25m", "0.25m/2deg"), so thresholds and bins set elsewhere
// are gated and shown without further changes. A new figure is one entry
// here plus its computation.
MetricTable RunMetricTable(const ErrorMetricsOptions& options);

// The entry with `key`, or nullptr.
const MetricDefinition* FindMetric(const MetricTable& table,
                                   const std::string& key);

// A figure over the repeats of a setting.
struct Spread {
  double min = 0.0;
  double median = 0.0;
  double max = 0.0;
};

// The spread of `metric` over the `runs` that have it; nullopt when none
// has it.
std::optional<Spread> SpreadOf(const MetricDefinition& metric,
                               const std::vector<const RunResult*>& runs);

// What a value of the unit is, for messages: "a number (metres)", "a
// fraction in [0, 1]", ...
std::string UnitDescription(MetricUnit unit);

}  // namespace vl
