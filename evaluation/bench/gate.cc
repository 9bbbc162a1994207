#include "evaluation/bench/gate.h"

#include <cstdio>
#include <functional>
#include <optional>
#include <vector>

namespace vl {
namespace {

struct Figure {
  const char* name;
  std::optional<double> Expectation::*bound;
  std::vector<const char*> path;  // Keys leading to the figure in a run.
  bool upper;
};

const Figure kFigures[] = {
    {"median_m", &Expectation::median_m, {"position_error_m", "median"}, true},
    {"p68_m", &Expectation::p68_m, {"position_error_m", "p68"}, true},
    {"p90_m", &Expectation::p90_m, {"position_error_m", "p90"}, true},
    {"p95_m", &Expectation::p95_m, {"position_error_m", "p95"}, true},
    {"max_m", &Expectation::max_m, {"position_error_m", "max"}, true},
    {"rmse_m", &Expectation::rmse_m, {"position_error_m", "rmse"}, true},
    {"rotation_median_deg",
     &Expectation::rotation_median_deg,
     {"rotation_error_deg", "median"},
     true},
    {"rotation_p95_deg",
     &Expectation::rotation_p95_deg,
     {"rotation_error_deg", "p95"},
     true},
    {"coverage", &Expectation::coverage, {"coverage"}, false},
    {"within_0_25m", &Expectation::within_0_25m, {"within_m", "0.25"}, false},
    {"within_0_5m", &Expectation::within_0_5m, {"within_m", "0.5"}, false},
    {"within_1m", &Expectation::within_1m, {"within_m", "1"}, false},
    {"within_5m", &Expectation::within_5m, {"within_m", "5"}, false},
    {"raw_median_m",
     &Expectation::raw_median_m,
     {"raw", "position_error_m", "median"},
     true},
    {"raw_p95_m",
     &Expectation::raw_p95_m,
     {"raw", "position_error_m", "p95"},
     true},
    {"peer_median_ratio",
     &Expectation::peer_median_ratio,
     {"peer_ratio", "median"},
     true},
    {"peer_time_ratio",
     &Expectation::peer_time_ratio,
     {"peer_ratio", "time_per_frame"},
     true},
};

std::optional<double> Lookup(const nlohmann::json& run, const Figure& f) {
  const nlohmann::json* node = &run;
  for (const char* key : f.path) {
    if (!node->is_object()) return std::nullopt;
    const auto it = node->find(key);
    if (it == node->end()) return std::nullopt;
    node = &*it;
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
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
                                           const nlohmann::json& results) {
  std::vector<GateFailure> failures;
  const nlohmann::json runs = results.value("runs", nlohmann::json::array());
  for (const Expectation& e : scenario.expect) {
    int matched = 0;
    for (const nlohmann::json& run : runs) {
      if (run.value("dataset", "") != e.dataset) continue;
      if (!e.query.empty() && run.value("query", "") != e.query) continue;
      ++matched;
      const std::string id = run.value("id", "?");
      if (run.value("status", "") != "ok") {
        GateFailure f;
        f.run_id = id;
        f.line = e.line;
        f.problem = "did not complete (" + run.value("error", "unknown") + ")";
        failures.push_back(f);
        continue;
      }
      for (const Figure& figure : kFigures) {
        const std::optional<double> bound = e.*figure.bound;
        if (!bound) continue;
        GateFailure f;
        f.run_id = id;
        f.line = e.line;
        f.figure = figure.name;
        f.bound = *bound;
        f.upper = figure.upper;
        const std::optional<double> achieved = Lookup(run, figure);
        if (!achieved) {
          f.problem = std::string("has no figure ") + figure.name;
          failures.push_back(f);
          continue;
        }
        f.achieved = *achieved;
        if (figure.upper ? f.achieved > f.bound : f.achieved < f.bound) {
          failures.push_back(f);
        }
      }
    }
    if (matched == 0) {
      GateFailure f;
      f.line = e.line;
      f.problem = "no run matched dataset '" + e.dataset + "'" +
                  (e.query.empty() ? "" : " query '" + e.query + "'");
      failures.push_back(f);
    }
  }
  return failures;
}

}  // namespace vl
