#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "localizer/dataset/manifest.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/geometry/tum.h"

namespace vl {

// The peer baseline: COLMAP's own tools localize a query on the survey frames
// vl builds from. The survey is mapped with feature_extractor +
// sequential_matcher (exhaustive_matcher for an intermittent survey) +
// mapper; the query images are then extracted into a copy of that database,
// matched against the survey images (matches_importer over the pairs a
// sequential matcher would form on the interleaved frames, or all survey
// images for an unordered survey) and registered by image_registrator. The
// largest sub-model is aligned to the survey ground truth as vl-build's
// survey-gt alignment does (Sim3 of camera centres and axes).
struct PeerOptions {
  std::string colmap = "colmap";  // Executable (PATH lookup).
  int threads = 2;                // COLMAP's num_threads options.
  int max_features = 8000;        // SIFT keypoints per image (vl-build's).
  // Survey images each query is matched with: the nearest in time (and the
  // sequential matcher's overlap for the survey), count.
  int overlap = 10;
  int frame_step = 1;  // Every K-th survey image (the survey's frame_step).
  // Self-calibration, as vl-build --refine-intrinsics: the mapper refines the
  // focal length and distortion (a PINHOLE camera gains OpenCV terms), and
  // the queries are registered with the refined camera.
  bool refine_intrinsics = false;
  unsigned seed = 0;  // The mapper's --random_seed.

  void Check() const;
};

// COLMAP's survey map, cached under its folder (map.json marks it done).
struct PeerMap {
  bool ok = false;
  std::string error;
  std::filesystem::path dir;    // Holds database.db, sparse/N, logs.
  std::filesystem::path model;  // The largest sub-model (sparse/N).
  int survey_images = 0;        // Images given to COLMAP.
  int registered = 0;           // Of them in the largest sub-model.
  double extract_s = 0.0, match_s = 0.0, mapper_s = 0.0;  // Wall seconds.
  Sim3d world_from_model;        // Survey-gt alignment.
  double alignment_rms_m = 0.0;  // Metres.
};

struct PeerQueryResult {
  bool ok = false;
  std::string error;
  int frames = 0;      // Query images.
  int registered = 0;  // Of them registered.
  double extract_s = 0.0, match_s = 0.0, register_s = 0.0;  // Wall seconds.
  Trajectory trajectory;  // world_from_cam at the query images' times.

  // Wall milliseconds per query image of extract + match + register.
  double ms_per_frame() const {
    return frames > 0 ? 1000.0 * (extract_s + match_s + register_s) / frames
                      : 0.0;
  }
};

// An image given to COLMAP: its name as COLMAP stores it (relative to the
// image root) and its time.
struct PeerImage {
  std::string name;
  double t = 0.0;              // Seconds.
  std::filesystem::path file;  // The dataset's image (absolute).
};

// One COLMAP command: its arguments after the program (the command's name
// first) and where its output goes.
struct ColmapCommand {
  std::vector<std::string> args;
  std::filesystem::path log;
};

// What BuildPeerMap does in `dir`: the survey images it links under
// dir/images and its feature extraction, matching and mapping commands, in
// order. Lists the survey and reads its camera; writes nothing. The runner
// hashes it (with `dir` a placeholder) into the map's cache key.
struct PeerMapPlan {
  std::vector<PeerImage> survey;
  std::vector<ColmapCommand> commands;
};
PeerMapPlan PlanPeerMap(const DatasetManifest& dataset,
                        const std::filesystem::path& dir,
                        const PeerOptions& options);

// What LocalizePeerQuery does in `dir` against `map` (whose dir and model
// may be placeholders): the query images, the (query, survey) pairs matched
// and the extraction, matching, registration and conversion commands.
struct PeerQueryPlan {
  std::vector<PeerImage> queries;
  std::vector<std::pair<std::string, std::string>> pairs;
  std::vector<ColmapCommand> commands;
};
PeerQueryPlan PlanPeerQuery(const DatasetManifest& dataset,
                            const Sequence& query, const PeerMap& map,
                            const std::filesystem::path& dir,
                            const PeerOptions& options);

// Maps the survey with COLMAP into `dir` (reused when dir/map.json records a
// successful map; the caller keys dir by the inputs). Failures are statuses
// with the reason and log.
PeerMap BuildPeerMap(const DatasetManifest& dataset,
                     const std::filesystem::path& dir,
                     const PeerOptions& options);

// The map BuildPeerMap recorded in dir/map.json. Throws FileError when it is
// missing or malformed.
PeerMap ReadPeerMap(const std::filesystem::path& dir);

// Registers the query's images against `map`, working in `dir`.
PeerQueryResult LocalizePeerQuery(const DatasetManifest& dataset,
                                  const Sequence& query, const PeerMap& map,
                                  const std::filesystem::path& dir,
                                  const PeerOptions& options);

// The pairs (query image name, survey image name) the peer matches: each
// query with the `overlap` survey images nearest in time, or with all of them
// when `unordered`. Names are as COLMAP stores them (relative to the image
// root). Pure; exposed for tests.
std::vector<std::pair<std::string, std::string>> PeerQueryPairs(
    const std::vector<std::pair<std::string, double>>& queries,
    const std::vector<std::pair<std::string, double>>& survey, int overlap,
    bool unordered);

}  // namespace vl
