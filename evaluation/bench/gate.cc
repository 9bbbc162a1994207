#include "evaluation/bench/gate.h"

#include <cstdio>
#include <optional>

#include "evaluation/results/metric_table.h"
#include "localizer/base/stats.h"

namespace vl {
namespace {

// Whether `run` is one of the runs `e` bounds.
bool Selects(const Expectation& e, const RunResult& run) {
  return run.dataset == e.dataset &&
         (e.query.empty() || run.query == e.query) &&
         (!e.mode || run.settings.mode == *e.mode) &&
         (!e.slowdown || run.settings.slowdown == *e.slowdown) &&
         (!e.cores || run.settings.cores == *e.cores);
}

// The runs `e` selects, the repeats of a setting grouped (RepeatGroups).
std::vector<std::vector<const RunResult*>> Groups(
    const Expectation& e, const ScenarioResult& results) {
  std::vector<const RunResult*> selected;
  for (const RunResult& run : results.runs) {
    if (Selects(e, run)) selected.push_back(&run);
  }
  return RepeatGroups(selected);
}

// The median over a group's runs of one figure; nullopt if a run lacks it.
std::optional<double> MedianOf(const MetricDefinition& metric,
                               const std::vector<const RunResult*>& group) {
  std::vector<double> values;
  for (const RunResult* run : group) {
    const std::optional<double> v = metric.value(*run);
    if (!v) return std::nullopt;
    values.push_back(*v);
  }
  return Percentile(values, 0.5);
}

// The failures of one group (a run, or the repeats of a setting, whose
// medians are gated) against one expectation, in table order.
void CheckGroup(const Expectation& e,
                const std::vector<const RunResult*>& group,
                const MetricTable& table, std::vector<GateFailure>* failures) {
  GateFailure f;
  f.run_id = group[0]->id;
  if (group.size() > 1) {
    f.run_id += " (median of " + std::to_string(group.size()) + " repeats)";
  }
  f.line = e.line;
  for (const RunResult* run : group) {
    if (run->ok()) continue;
    f.run_id = run->id;
    f.problem = "did not complete (" +
                (run->error.empty() ? std::string("unknown") : run->error) +
                ")";
    failures->push_back(f);
    return;
  }
  for (const MetricDefinition& metric : table) {
    const auto bound = e.bounds.find(metric.key);
    if (bound == e.bounds.end()) continue;
    GateFailure m = f;
    m.figure = metric.key;
    m.bound = bound->second;
    m.upper = metric.bound == MetricBound::kUpper;
    const std::optional<double> achieved = MedianOf(metric, group);
    if (!achieved) {
      m.problem = "has no figure " + metric.key;
      failures->push_back(m);
      continue;
    }
    m.achieved = *achieved;
    if (m.upper ? m.achieved > m.bound : m.achieved < m.bound) {
      failures->push_back(m);
    }
  }
}

// "dataset 'street' query 'same-day' mode realtime": what `e` selects.
std::string Selection(const Expectation& e) {
  std::string text = "dataset '" + e.dataset + "'";
  if (!e.query.empty()) text += " query '" + e.query + "'";
  if (e.mode) text += " mode " + *e.mode;
  if (e.slowdown) text += " slowdown " + FormatThreshold(*e.slowdown);
  if (e.cores) text += " cores " + std::to_string(*e.cores);
  return text;
}

}  // namespace

std::string GateFailure::Describe() const {
  char buffer[512];
  if (!problem.empty()) {
    std::snprintf(buffer, sizeof(buffer), "expectation on line %d: %s%s%s",
                  line, run_id.empty() ? "" : "run ", run_id.c_str(),
                  (run_id.empty() ? problem : ": " + problem).c_str());
  } else {
    const double shortfall = upper ? achieved - bound : bound - achieved;
    std::snprintf(buffer, sizeof(buffer),
                  "run %s: %s = %.4g, expected %s %.4g (short by %.4g; "
                  "expectation on line %d)",
                  run_id.c_str(), figure.c_str(), achieved,
                  upper ? "<=" : ">=", bound, shortfall, line);
  }
  return buffer;
}

std::vector<GateFailure> CheckExpectations(const Scenario& scenario,
                                           const ScenarioResult& results) {
  const MetricTable table = RunMetricTable(scenario.metrics);
  std::vector<GateFailure> failures;
  for (const Expectation& e : scenario.expect) {
    const auto groups = Groups(e, results);
    for (const auto& group : groups) CheckGroup(e, group, table, &failures);
    if (groups.empty()) {
      GateFailure f;
      f.line = e.line;
      f.problem = "no run matched " + Selection(e);
      failures.push_back(f);
    }
  }
  return failures;
}

}  // namespace vl
