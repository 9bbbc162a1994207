#pragma once

#include <filesystem>
#include <string>

#include "evaluation/metrics/trajectory_evaluation.h"
#include "localizer/geometry/trajectory_io.h"
#include "localizer/geometry/tum.h"

namespace vl {

// Reading the trajectory files of every format vl-eval takes
// (docs/trajectory.md), and how their poses pair.

// A trajectory file to read, with the times file of a KITTI file (empty: none).
struct TrajectoryFile {
  std::filesystem::path path;
  TrajectoryFormat format = TrajectoryFormat::kTum;
  std::filesystem::path times;
};

struct LoadedTrajectory {
  Trajectory poses;
  PoseKey key = PoseKey::kTime;  // How its poses are identified.
};

// Reads `file` per its format. Throws FileError for a missing or malformed
// file (or times file), ConfigError for a times file with a format other than
// KITTI.
LoadedTrajectory ReadTrajectoryFile(const TrajectoryFile& file);

// How the poses of a ground truth and an estimate keyed as given pair up:
// the common key. Throws ConfigError naming `estimate` when they cannot pair
// (names against times, or a timed estimate against an untimed ground truth).
PoseKey PairingKey(PoseKey ground_truth, PoseKey estimate,
                   const std::filesystem::path& estimate_path);

}  // namespace vl
