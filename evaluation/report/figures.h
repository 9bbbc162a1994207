#pragma once

#include <string>
#include <vector>

#include "evaluation/report/baseline.h"
#include "evaluation/report/canvas.h"
#include "evaluation/report/tables.h"
#include "evaluation/results/run_result.h"

namespace vl {

// The report's figures, one function each: every one draws from typed
// results into the canvas (a gnuplot PNG with its numbers in files beside
// it) and warns instead when its inputs are missing. `name` prefixes the
// files it writes in the assets folder.

// Position-error CDFs of the runs of one dataset and query: filtered and raw
// per run (one colour per run), the peer's and other methods' once, and the
// baseline's median, p90 and p95 as points; with a table of the series
// (NAME.csv).
void ErrorCdfFigure(ReportCanvas* canvas, const std::string& name,
                    const std::string& group,
                    const std::vector<const RunResult*>& runs,
                    const Baseline& baseline);

// Ground truth and estimate top-down, the estimate coloured by its
// position error, from the run's errors CSV, and the change of its figures
// against the baseline run. False (and nothing drawn) when the errors CSV
// cannot be read.
bool TrajectoryFigure(ReportCanvas* canvas, const std::string& name,
                      const RunResult& run, const Baseline& baseline);

// Position error over time, with the diagnostics' tracked points and
// inliers on a second axis.
void ErrorOverTimeFigure(ReportCanvas* canvas, const std::string& name,
                         const RunResult& run);

// Ground-truth and estimated height (z) over time, from the run's errors
// CSV.
void HeightOverTimeFigure(ReportCanvas* canvas, const std::string& name,
                          const RunResult& run);

// Histogram of the run's per-frame latency (the diagnostics' latency_ms:
// frame arrival to pose), with its bins in NAME.csv; nothing when the
// diagnostics have no latencies.
void LatencyHistogramFigure(ReportCanvas* canvas, const std::string& name,
                            const RunResult& run);

// Rotation-error CDFs of the filtered trajectories of a group's runs, with
// a table of the series (NAME.csv).
void RotationCdfFigure(ReportCanvas* canvas, const std::string& name,
                       const std::string& group,
                       const std::vector<const RunResult*>& runs);

// Recall against position threshold: per run, the fraction of ground-truth
// frames within each threshold (a log grid from 1 cm to 10 m and the
// scenario's thresholds; NAME.csv, one column per run), and the scenario's
// (metres, degrees) bins as points at their metres.
void RecallFigure(ReportCanvas* canvas, const std::string& name,
                  const std::string& group,
                  const std::vector<const RunResult*>& runs);

// Box plots of the per-frame position error per sweep setting of a group
// (repeats pooled): p5, p25, median, p75, p95, with a table of them
// (NAME.csv).
void SettingsBoxFigure(ReportCanvas* canvas, const std::string& name,
                       const std::string& group,
                       const std::vector<const RunResult*>& runs);

// Points per min-frames threshold per dataset, with the points the
// observations histogram says each threshold keeps.
void PointsKeptFigure(ReportCanvas* canvas, const BuildsByDataset& builds);

// Observations per point (CDF) per dataset, from the uncompressed build's
// observations histogram.
void ObservationsFigure(ReportCanvas* canvas, const BuildsByDataset& builds);

// Model size against median position error per dataset and query.
void StorageFigure(ReportCanvas* canvas,
                   const std::vector<const RunResult*>& runs);

}  // namespace vl
