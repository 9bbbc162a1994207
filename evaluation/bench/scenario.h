#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vl {

// A dataset that vl-synth generates (SPEC.md: vl-synth --world ...).
struct SyntheticDataset {
  std::string world;      // "street" or "cafe".
  int seed = 1;           // Generator seed.
  bool quick = false;     // vl-synth --quick: a short, small dataset.
  double length_m = 0.0;  // Metres of route; 0 = the generator's default.
  std::string size;       // "WxH" pixels; empty = the generator's default.
};

struct ScenarioDataset {
  std::string name;  // Names the dataset in results and expectations.
  std::optional<SyntheticDataset> synthetic;  // Either this...
  std::filesystem::path manifest;    // ...or a dataset.yaml (absolute).
  std::vector<std::string> queries;  // Empty = all of the dataset's queries.
  // Localize each survey image against a model built without it (image sets
  // such as Strecha), as the one query "leave-one-out"; excludes `queries`.
  bool leave_one_out = false;
};

// vl-build settings shared by every model of the scenario.
struct BuildSettings {
  int frame_step = 10;              // Survey frames between selected frames.
  int window = 300;                 // Frames of the matching window.
  std::string align = "survey-gt";  // vl-build --align value.
};

// One model-compression setting of the sweep (vl-build --min-frames,
// --descriptors).
struct Compression {
  int min_frames = 0;               // Keep points seen in >= this many frames.
  std::string descriptors = "all";  // "all" or "mean".
};

struct Sweep {
  std::vector<Compression> compression = {Compression()};
  std::vector<int> cores = {2};                 // CPU cores per run.
  std::vector<std::string> mode = {"offline"};  // "offline" or "realtime".
};

// The CI gate: every run of `dataset` (and `query`, when given) must meet each
// bound that is set.
struct Expectation {
  std::string dataset;
  std::string query;  // Empty = every query.
  int line = 0;       // Line in the scenario file, for messages.
  // Upper bounds, metres / degrees.
  std::optional<double> median_m, p68_m, p90_m, p95_m, max_m, rmse_m;
  std::optional<double> rotation_median_deg, rotation_p95_deg;
  // Of the unfiltered poses (vl-localize diagnostics raw_* columns), metres.
  std::optional<double> raw_median_m, raw_p95_m;
  // Lower bounds, fractions in [0, 1] of ground-truth frames.
  std::optional<double> coverage;
  std::optional<double> within_0_25m, within_0_5m, within_1m, within_5m;
  // Against the peer (scenario `peer`), upper bounds on vl / peer ratios of
  // the median position error and of the time per query frame.
  std::optional<double> peer_median_ratio, peer_time_ratio;
};

struct Scenario {
  std::filesystem::path file;  // The scenario file (absolute).
  std::string name;
  std::vector<ScenarioDataset> datasets;
  BuildSettings build;
  Sweep sweep;
  std::vector<Expectation> expect;
  double max_dt_s = 0.02;  // Seconds: trajectory association tolerance.
  // Also localize every query with this peer's own tools ("colmap"), or not
  // ("none"); leave-one-out datasets are left to vl.
  std::string peer = "none";

  void Check() const;
};

// Parses a scenario (see scenarios/example.yaml). Unknown keys, wrong types,
// missing required keys and invalid values throw FileError naming the file,
// the line and the key. Relative manifest paths are resolved against the
// scenario's folder.
Scenario ParseScenario(const std::string& text,
                       const std::filesystem::path& file);
Scenario ReadScenario(const std::filesystem::path& path);

}  // namespace vl
