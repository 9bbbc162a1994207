#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/metrics/metrics.h"
#include "evaluation/metrics/trajectory_evaluation.h"
#include "evaluation/results/run_result.h"
#include "evaluation/scoring/trajectory_files.h"

namespace vl {

// A dataset that vl-synth generates (docs/command_line.md: vl-synth --world
// ...).
struct SyntheticDataset {
  std::string world;      // "street" or "cafe".
  int seed = 1;           // Generator seed.
  bool quick = false;     // vl-synth --quick: a short, small dataset.
  double length_m = 0.0;  // Metres of route; 0 = the generator's default.
  std::string size;       // "WxH" pixels; empty = the generator's default.
  bool phone = false;     // vl-synth --phone: a hand-held phone's recording.
  // How the phone's recording becomes the dataset: "" (vl-synth's own
  // dataset.yaml), or through `vl-data import video` (survey, queries, GPS
  // and vl-synth's exact ground truth) with the camera from the calibration
  // video ("calibration") or from self-calibration ("self-calibration": the
  // nominal camera.yaml imported, vl-build --refine-intrinsics, vl-localize
  // --model-camera).
  std::string import;
  // The read-out the import states for the phone's rolling shutter, seconds
  // (vl-data import video --rolling-shutter-s; 0: none stated).
  double rolling_shutter_s = 0.0;
};

// The sweep's axes: every combination is one run per dataset and query. An
// axis is a list here, a field of RunSettings and a line of ExpandSweep.
struct Sweep {
  std::vector<Compression> compression = {Compression()};
  std::vector<int> cores = {2};                 // CPU cores per run.
  std::vector<std::string> mode = {"offline"};  // "offline" or "realtime".
  // vl-localize --gate: "joint" or "per-component"; "" = the tool's default.
  std::vector<std::string> gate = {""};
  // Emulated device slowdowns (>= 1) of the real-time runs; offline runs
  // are made once, at 1.
  std::vector<double> slowdown = {1.0};
  // vl-localize --publish of the real-time runs: "estimate" or "predicted";
  // "" = the tool's default. Offline runs are made once, without it.
  std::vector<std::string> publish = {""};

  void Check() const;
};

struct ScenarioDataset {
  std::string name;  // Names the dataset in results and expectations.
  std::optional<SyntheticDataset> synthetic;  // Either this...
  std::filesystem::path manifest;    // ...or a dataset.yaml (absolute).
  std::vector<std::string> queries;  // Empty = all of the dataset's queries.
  // Localize each survey image against a model built without it (image sets
  // such as Strecha), as the one query "leave-one-out"; excludes `queries`.
  bool leave_one_out = false;
  // This dataset's sweep: the scenario's, with the axes that the dataset's
  // `sweep:` lists replaced (a full-size dataset only in real time, say).
  std::optional<Sweep> sweep;
};

// The runs an expectation's bounds are factors of (`relative_to:`): the
// gated run's setting on another dataset (and query, and mode, when given).
struct ExpectationReference {
  std::string dataset;
  std::string query;  // Empty = the gated run's query.
  // "offline" or "realtime"; unset = the gated run's mode.
  std::optional<std::string> mode;
};

// The CI gate: every run of `dataset` (and `query`, when given) must meet each
// bound that is set.
// The bounds of a real-time setting gate the median of its repeats.
struct Expectation {
  std::string dataset;
  std::string query;  // Empty = every query.
  // Selectors: only runs of this mode, slowdown and core budget; unset =
  // any.
  std::optional<std::string> mode;
  std::optional<double> slowdown;
  std::optional<int> cores;
  int line = 0;  // Line in the scenario file, for messages.
  // Metric key (RunMetricTable: "median_m", "coverage", ...) -> bound: an
  // upper bound for errors and ratios, a lower one for fractions.
  std::map<std::string, double> bounds;
  // Set: each bound is a factor (> 0) of the reference runs' figure, so
  // that `median_m: 1.5` gates a run at 1.5 times the reference's median
  // in the same run of the scenario, not at a number copied from an
  // earlier one.
  std::optional<ExpectationReference> relative_to;
};

// A system scored beside vl on every dataset and query (`methods:`): vl
// itself, COLMAP's own localization (`colmap`, as `peer: colmap`), or a
// trajectory made elsewhere (`file:`).
struct ScenarioMethod {
  explicit ScenarioMethod(std::string name = "") : name(std::move(name)) {}

  std::string name;  // "vl", "colmap" or the file method's name.
  // A file method's trajectory of each query: a path (absolute after parsing)
  // in which {dataset} and {query} stand for their names. Empty otherwise.
  std::string file;
  TrajectoryFormat format = TrajectoryFormat::kTum;
  std::string times;  // A KITTI file's times file, as `file`; empty = none.

  bool IsFile() const { return !file.empty(); }
  // The files of `dataset`'s `query`.
  TrajectoryFile For(const std::string& dataset,
                     const std::string& query) const;
};

struct Scenario {
  std::filesystem::path file;  // The scenario file (absolute).
  std::string name;
  std::vector<ScenarioDataset> datasets;
  BuildSettings build;
  Sweep sweep;
  std::vector<Expectation> expect;
  // Runs of each real-time setting, each with its own seed (offline runs
  // are deterministic and made once).
  int repeat = 1;
  double max_dt_s = 0.02;  // Seconds: trajectory association tolerance.
  // Score against the ground truth interpolated at each pose's time
  // (position linear, rotation slerp) instead of its nearest sample.
  bool interpolate = false;
  // Position thresholds (`thresholds_m:`) and (metres, degrees) bins
  // (`bins:`) every run is scored with; expect: keys and report columns
  // follow from them (RunMetricTable).
  ErrorMetricsOptions metrics;
  // Also localize every query with this peer's own tools ("colmap"), or not
  // ("none"); leave-one-out datasets are left to vl.
  std::string peer = "none";
  // Runs of the peer, each map and query made afresh with its own seed
  // (COLMAP's --random_seed 0, 1, ...): COLMAP's matching and mapping are not
  // repeatable, so one run may be its best or its worst. The run whose
  // median error is the median of the runs' stands for the peer.
  int peer_repeat = 1;
  // vl first; "colmap" here and peer: colmap say the same.
  std::vector<ScenarioMethod> methods = {ScenarioMethod("vl")};

  void Check() const;
  // The sweep of dataset `i`: its own, else the scenario's.
  const Sweep& SweepOf(int i) const;
  // How every trajectory of the sweep is scored (EvaluateRun).
  TrajectoryEvaluationOptions Evaluation() const;
};

// Parses a scenario (see scenarios/example.yaml). Unknown keys, wrong types,
// missing required keys and invalid values throw FileError naming the file,
// the line and the key. Relative manifest paths are resolved against the
// scenario's folder.
Scenario ParseScenario(const std::string& text,
                       const std::filesystem::path& file);
Scenario ReadScenario(const std::filesystem::path& path);

}  // namespace vl
