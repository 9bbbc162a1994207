#pragma once

#include <string>
#include <vector>

#include "evaluation/report/canvas.h"
#include "evaluation/report/document.h"
#include "evaluation/results/metric_table.h"
#include "evaluation/results/run_result.h"

namespace vl {

// The feasibility figure and table: the real-time runs' live accuracy,
// availability and pose rate against device slowdown (docs/realtime.md).

// One real-time setting of a dataset and query, with its repeats.
struct FeasibilitySetting {
  std::string dataset, query;
  RunSettings settings;                   // The first repeat's.
  std::vector<const RunResult*> repeats;  // Finished ones, in run order.

  // "mf0-all c2": the line of the figure the setting is on.
  std::string Line() const;
};

// The finished real-time runs of `results` by setting, ordered by dataset,
// query, compression, core budget (largest first) and slowdown.
std::vector<FeasibilitySetting> FeasibilitySettings(
    const ScenarioResult& results);

// The metric keys the feasibility table shows, in column order.
const std::vector<std::string>& FeasibilityFigures();

// One row per setting: dataset, query, compression, cores, slowdown,
// repeats, then per figure of FeasibilityFigures() its median over the
// repeats with min and max beside it.
ReportTable FeasibilityTable(const std::vector<FeasibilitySetting>& settings,
                             const MetricTable& metrics);

// Per dataset and query (`group` names them): live median and p95 error,
// availability and poses per device second against slowdown, one line per
// compression and core budget (median, min to max as error bars), with the
// reference work's phone estimate (4 poses/s at slowdown 10) as a point.
void FeasibilityFigure(ReportCanvas* canvas, const std::string& name,
                       const std::string& group,
                       const std::vector<const FeasibilitySetting*>& settings,
                       const MetricTable& metrics);

}  // namespace vl
