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

// The runs `e.relative_to` compares `run` with: its setting on the
// reference dataset and query (and mode, when given), the repeats included.
std::vector<const RunResult*> ReferenceRuns(const ExpectationReference& ref,
                                            const RunResult& run,
                                            const ScenarioResult& results) {
  RunSettings wanted = run.settings;
  if (ref.mode && *ref.mode != wanted.mode) {
    wanted.mode = *ref.mode;
    // Slowdown and publish policy are real-time axes (offline runs are made
    // at slowdown 1): a real-time run's offline reference has neither.
    if (wanted.mode == "offline") {
      wanted.slowdown = 1.0;
      wanted.publish.clear();
    }
  }
  const std::string& query = ref.query.empty() ? run.query : ref.query;
  std::vector<const RunResult*> reference;
  for (const RunResult& r : results.runs) {
    if (r.dataset == ref.dataset && r.query == query &&
        SameSetting(r.settings, wanted)) {
      reference.push_back(&r);
    }
  }
  return reference;
}

// The first run of `group` that did not complete, if any.
const RunResult* FirstFailed(const std::vector<const RunResult*>& group) {
  for (const RunResult* run : group) {
    if (!run->ok()) return run;
  }
  return nullptr;
}

// "did not complete (its error)".
std::string NotCompleted(const RunResult& run) {
  return "did not complete (" +
         (run.error.empty() ? std::string("unknown") : run.error) + ")";
}

// One figure of a group against its bound (absolute, or a factor of the
// reference group's figure); appends the failure, if any.
void CheckFigure(const MetricDefinition& metric, double bound,
                 const std::vector<const RunResult*>& group,
                 const std::vector<const RunResult*>& reference, GateFailure m,
                 std::vector<GateFailure>* failures) {
  m.figure = metric.key;
  m.upper = metric.bound == MetricBound::kUpper;
  m.bound = bound;
  if (!reference.empty()) {
    const std::optional<double> base = MedianOf(metric, reference);
    if (!base) {
      m.problem =
          "reference run " + m.reference_run + " has no figure " + metric.key;
      failures->push_back(m);
      return;
    }
    m.factor = bound;
    m.reference = *base;
    m.bound = bound * *base;
  }
  const std::optional<double> achieved = MedianOf(metric, group);
  if (!achieved) {
    m.problem = "has no figure " + metric.key;
    failures->push_back(m);
    return;
  }
  m.achieved = *achieved;
  if (m.upper ? m.achieved > m.bound : m.achieved < m.bound) {
    failures->push_back(m);
  }
}

// The failures of one group (a run, or the repeats of a setting, whose
// medians are gated) against one expectation, in table order.
void CheckGroup(const Expectation& e,
                const std::vector<const RunResult*>& group,
                const ScenarioResult& results, const MetricTable& table,
                std::vector<GateFailure>* failures) {
  GateFailure f;
  f.run_id = group[0]->id;
  if (group.size() > 1) {
    f.run_id += " (median of " + std::to_string(group.size()) + " repeats)";
  }
  f.line = e.line;
  if (const RunResult* failed = FirstFailed(group)) {
    f.run_id = failed->id;
    f.problem = NotCompleted(*failed);
    failures->push_back(f);
    return;
  }
  std::vector<const RunResult*> reference;
  if (e.relative_to) {
    reference = ReferenceRuns(*e.relative_to, *group[0], results);
    if (reference.empty()) {
      f.problem = "has no reference run (" + e.relative_to->dataset + " " +
                  (e.relative_to->query.empty() ? group[0]->query
                                                : e.relative_to->query) +
                  " " + SettingLabel(group[0]->settings) + ")";
      failures->push_back(f);
      return;
    }
    f.reference_run = reference[0]->id;
    if (const RunResult* failed = FirstFailed(reference)) {
      f.problem = "reference run " + failed->id + " " + NotCompleted(*failed);
      failures->push_back(f);
      return;
    }
  }
  for (const MetricDefinition& metric : table) {
    const auto bound = e.bounds.find(metric.key);
    if (bound == e.bounds.end()) continue;
    CheckFigure(metric, bound->second, group, reference, f, failures);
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
    char relative[256] = "";
    if (factor) {
      std::snprintf(relative, sizeof(relative), "%.4gx %s's %.4g; ", *factor,
                    reference_run.c_str(), reference);
    }
    std::snprintf(buffer, sizeof(buffer),
                  "run %s: %s = %.4g, expected %s %.4g (%sshort by %.4g; "
                  "expectation on line %d)",
                  run_id.c_str(), figure.c_str(), achieved,
                  upper ? "<=" : ">=", bound, relative, shortfall, line);
  }
  return buffer;
}

std::vector<GateFailure> CheckExpectations(const Scenario& scenario,
                                           const ScenarioResult& results) {
  const MetricTable table = RunMetricTable(scenario.metrics);
  std::vector<GateFailure> failures;
  for (const Expectation& e : scenario.expect) {
    const auto groups = Groups(e, results);
    for (const auto& group : groups) {
      CheckGroup(e, group, results, table, &failures);
    }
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
