#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "localizer/geometry/rigid3.h"

namespace vl {

// One line of a TUM trajectory (docs/trajectory.md): `t tx ty tz qx qy qz qw`,
// the pose world_from_cam; or, for position-only ground truth, `t tx ty tz`.
struct StampedPose {
  double t = 0.0;  // Seconds from the start of the video.
  Rigid3d world_from_cam;
  bool has_rotation = true;  // False for position-only lines.
};

using Trajectory = std::vector<StampedPose>;

// Formats one line (no newline), with enough digits to round-trip doubles
// closely (times to 1 us, positions to 1e-9 m, quaternions to 1e-12).
std::string FormatTumLine(const StampedPose& pose);
// Parses one non-comment line; nullopt with *why set if malformed.
std::optional<StampedPose> ParseTumLine(const std::string& line,
                                        std::string* why);

// Throws FileError naming the file and line on a malformed line, NaN or
// non-unit quaternion (|q| off by more than 1e-3; normalised otherwise).
Trajectory ReadTum(const std::filesystem::path& path);
// Atomic (temp file + rename). `header` lines are written as `# ...` comments.
void WriteTum(const std::filesystem::path& path, const Trajectory& trajectory,
              const std::string& header = "");

}  // namespace vl
