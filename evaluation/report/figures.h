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

// Ground truth and estimate top-down, from the run's errors CSV, and the
// change of its figures against the baseline run. False (and nothing
// drawn) when the errors CSV cannot be read.
bool TrajectoryFigure(ReportCanvas* canvas, const std::string& name,
                      const RunResult& run, const Baseline& baseline);

// Position error over time, with the diagnostics' tracked points and
// inliers on a second axis.
void ErrorOverTimeFigure(ReportCanvas* canvas, const std::string& name,
                         const RunResult& run);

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
