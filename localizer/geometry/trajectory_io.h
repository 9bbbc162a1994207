#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "localizer/geometry/tum.h"

namespace vl {

// Trajectory files of other tools, beside TUM (tum.h); docs/trajectory.md.
//
// KITTI odometry poses: one line per frame, the 12 values of the 3x4
// row-major matrix [R | t] of world_from_cam. The file holds no times: pose i
// gets times[i] when `times` is given (a times file's values, one per line),
// else t = i, so that two KITTI files pair by line number as `evo_ape kitti`
// pairs them. Throws FileError naming the file and line on a malformed line,
// a non-finite value or a matrix that is not a rotation (|R^T R - I| > 1e-3;
// orthonormalised otherwise), and when `times` has another length.
Trajectory ReadKitti(const std::filesystem::path& path,
                     const std::vector<double>& times = {});
// Writes the poses (all 12 values, 9 decimals; a pose without rotation gets
// the identity) and, when `times_path` is not empty, their times there (one
// per line, seconds, 6 decimals), each atomically.
void WriteKitti(const std::filesystem::path& path, const Trajectory& trajectory,
                const std::filesystem::path& times_path = {});

// visuallocalization.net (and kapture's export for it) results: one line per
// image, `name qw qx qy qz tx ty tz`, the pose cam_from_world (COLMAP's
// convention), keyed by the image's name. Poses are read as world_from_cam
// with StampedPose::name set and t = line number from 0. Throws FileError
// naming the file and line on a malformed line, a non-unit quaternion or a
// name given twice.
Trajectory ReadVisualLocalizationResults(const std::filesystem::path& path);
// Writes one line per pose, atomically; throws ConfigError naming the file for
// a pose without a name or rotation (the format has no position-only form).
void WriteVisualLocalizationResults(const std::filesystem::path& path,
                                    const Trajectory& trajectory);

// COLMAP's text model images.txt: per image a line `IMAGE_ID QW QX QY QZ TX
// TY TZ CAMERA_ID NAME` (the pose cam_from_world) and a line of its 2D
// points, which is skipped. Poses are read as world_from_cam in the model's
// frame, keyed by NAME (StampedPose::name), t = their order from 0. Throws
// FileError naming the file and line on a malformed pose line, a non-unit
// quaternion or a name given twice.
Trajectory ReadColmapImages(const std::filesystem::path& images_txt);
// Writes one image per pose (IMAGE_ID from 1, CAMERA_ID 1, no 2D points),
// atomically; throws ConfigError naming the file for a pose without a name or
// rotation.
void WriteColmapImages(const std::filesystem::path& images_txt,
                       const Trajectory& trajectory);

// The formats trajectories are written and read in.
enum class TrajectoryFormat {
  kTum,     // tum.h; keyed by time.
  kKitti,   // 3x4 rows; keyed by time with a times file, else by line.
  kColmap,  // images.txt; keyed by image name.
  kVisualLocalization,  // `name qw qx qy qz tx ty tz`; keyed by image name.
};

// "tum", "kitti", "colmap" or "vlnet" (as on command lines); throws
// ConfigError naming the choices otherwise.
TrajectoryFormat ParseTrajectoryFormat(const std::string& name);
std::string TrajectoryFormatName(TrajectoryFormat format);

// Where WriteTrajectory puts a KITTI file's times: TRAJ.txt -> TRAJ.times.txt.
std::filesystem::path KittiTimesPath(const std::filesystem::path& path);

// Writes `trajectory` in `format`, atomically: TUM with `header` comments,
// KITTI with its times at KittiTimesPath(path), COLMAP images.txt and
// visuallocalization.net results (every pose needs a name).
void WriteTrajectory(const std::filesystem::path& path,
                     const Trajectory& trajectory, TrajectoryFormat format,
                     const std::string& header = "");

}  // namespace vl
