#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "localizer/geometry/rigid3.h"

namespace vl {

// One pose of a trajectory; in a TUM file (docs/trajectory.md) the line
// `t tx ty tz qx qy qz qw`, the pose world_from_cam.
struct StampedPose {
  double t = 0.0;  // Seconds from the start of the video.
  Rigid3d world_from_cam;
  bool has_rotation = true;  // False for position-only poses.
  // Image name, for files keyed by name (COLMAP images.txt,
  // visuallocalization.net results); empty otherwise.
  std::string name;
};

using Trajectory = std::vector<StampedPose>;

// The first line of a position-only TUM file: its rotations (written as
// `0 0 0 1`, so that evo reads the file) are not measured.
inline constexpr char kPositionOnlyLine[] = "# position-only";

// Formats one line (no newline), with enough digits to round-trip doubles
// closely (times to 1 us, positions to 1e-9 m, quaternions to 1e-12). A pose
// without rotation is written with the identity rotation `0 0 0 1`.
std::string FormatTumLine(const StampedPose& pose);
// Parses one non-comment line of 8 values, or of 4 (`t tx ty tz`, the older
// position-only form); nullopt with *why set if malformed.
std::optional<StampedPose> ParseTumLine(const std::string& line,
                                        std::string* why);

// Throws FileError naming the file and line on a malformed line, NaN or
// non-unit quaternion (|q| off by more than 1e-3; normalised otherwise).
// Poses of a file whose first line is kPositionOnlyLine, and 4-value lines,
// have no rotation.
Trajectory ReadTum(const std::filesystem::path& path);
// Atomic (temp file + rename). A trajectory whose poses have no rotation is
// written position-only: kPositionOnlyLine first, then 8 values per line.
// `header` lines are written as `# ...` comments. Throws ConfigError for a
// trajectory that mixes poses with and without rotation.
void WriteTum(const std::filesystem::path& path, const Trajectory& trajectory,
              const std::string& header = "");

}  // namespace vl
