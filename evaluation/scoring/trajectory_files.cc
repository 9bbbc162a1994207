#include "evaluation/scoring/trajectory_files.h"

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geometry/trajectory_io.h"

namespace vl {

LoadedTrajectory ReadTrajectoryFile(const TrajectoryFile& file) {
  if (!file.times.empty() && file.format != TrajectoryFormat::kKitti) {
    throw ConfigError("times file " + file.times.string() + " for " +
                      file.path.string() + ": only KITTI files take one");
  }
  LoadedTrajectory loaded;
  switch (file.format) {
    case TrajectoryFormat::kTum:
      loaded.poses = ReadTum(file.path);
      loaded.key = PoseKey::kTime;
      break;
    case TrajectoryFormat::kKitti:
      loaded.poses =
          ReadKitti(file.path, file.times.empty() ? std::vector<double>()
                                                  : ReadTimesFile(file.times));
      loaded.key = file.times.empty() ? PoseKey::kIndex : PoseKey::kTime;
      break;
    case TrajectoryFormat::kColmap:
      loaded.poses = ReadColmapImages(file.path);
      loaded.key = PoseKey::kName;
      break;
    case TrajectoryFormat::kVisualLocalization:
      loaded.poses = ReadVisualLocalizationResults(file.path);
      loaded.key = PoseKey::kName;
      break;
  }
  return loaded;
}

PoseKey PairingKey(PoseKey ground_truth, PoseKey estimate,
                   const std::filesystem::path& estimate_path) {
  if (ground_truth == estimate) return estimate;
  // An untimed KITTI estimate pairs line by line with a timed ground truth.
  if (estimate == PoseKey::kIndex && ground_truth == PoseKey::kTime) {
    return PoseKey::kIndex;
  }
  auto what = [](PoseKey key) -> std::string {
    switch (key) {
      case PoseKey::kTime:
        return "time";
      case PoseKey::kIndex:
        return "line";
      case PoseKey::kName:
        return "image name";
    }
    return "time";
  };
  throw ConfigError(estimate_path.string() + ": its poses are keyed by " +
                    what(estimate) + ", the ground truth's by " +
                    what(ground_truth) + "; they cannot be paired");
}

}  // namespace vl
