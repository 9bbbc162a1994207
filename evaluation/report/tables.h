#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/report/baseline.h"
#include "evaluation/report/document.h"
#include "evaluation/results/metric_table.h"
#include "evaluation/results/run_result.h"

namespace vl {

// The report's tables, each a pure function of typed results and the
// baseline; "–" marks a figure a run does not have.

// One row per run: its status and the metric table's summary columns, then
// the change against the baseline run of the same id for its delta ones.
ReportTable RunsTable(const ScenarioResult& results, const Baseline& baseline,
                      const MetricTable& metrics);

// vl beside the peer, per run with a peer result (no rows without).
ReportTable PeerTable(const ScenarioResult& results,
                      const MetricTable& metrics);

// vl beside each other method of a run (a scenario's `methods:` file
// entries), one row per run and method: the metric table's median, p95,
// coverage, bins, RPE per metre and jitter of both, the ratios vl / method
// and the method's status (no rows without methods).
ReportTable MethodsTable(const ScenarioResult& results,
                         const MetricTable& metrics);

// Frames, poses/s, latency and per-stage milliseconds per run with timing.
ReportTable TimingTable(const ScenarioResult& results,
                        const Baseline& baseline);

// The build reports of runs, by dataset and compression (one build each).
using BuildsByDataset =
    std::map<std::string, std::map<std::pair<int, std::string>, BuildSummary>>;
BuildsByDataset CollectBuilds(const std::vector<const RunResult*>& runs);

// One row per dataset and compression: points, descriptors, size, frames,
// alignment, and the change against the baseline's build.
ReportTable ModelStatisticsTable(const BuildsByDataset& builds,
                                 const BuildsByDataset& baseline);

// The finished runs the storage table and figure show: the first of each
// dataset, query and compression (the sweep's first core budget and mode).
std::vector<const RunResult*> StorageRuns(const ScenarioResult& results);
ReportTable StorageTable(const std::vector<const RunResult*>& runs,
                         const Baseline& baseline);

}  // namespace vl
