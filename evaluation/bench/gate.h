#pragma once

#include <optional>
#include <string>
#include <vector>

#include "evaluation/bench/scenario.h"
#include "evaluation/results/run_result.h"

namespace vl {

// One figure of one run that misses its expectation.
struct GateFailure {
  std::string run_id;  // Empty when no run matched the expectation.
  int line = 0;        // The expectation's line in the scenario.
  std::string figure;  // Metric key: "median_m", "coverage", ...
  double bound = 0.0;
  double achieved = 0.0;
  bool upper = true;    // Bound is a maximum (errors) or a minimum (fractions).
  std::string problem;  // Set instead of a figure: "no run matched", "failed".
  // relative_to: the reference runs (the first's id) whose figure, times
  // `factor`, is the bound.
  std::string reference_run;
  std::optional<double> factor;
  double reference = 0.0;

  // One line: which run and figure fell short and by how much.
  std::string Describe() const;
};

// Checks the runs of `results` each expectation selects (dataset, query,
// mode, slowdown, cores) against it, each figure as its entry of
// RunMetricTable(scenario.metrics) defines it; the repeats of a setting are
// gated by the median of their figures. A relative expectation's bound is
// its factor times the same figure of the reference runs: the same setting
// on the reference dataset and query (the median of their repeats).
std::vector<GateFailure> CheckExpectations(const Scenario& scenario,
                                           const ScenarioResult& results);

}  // namespace vl
