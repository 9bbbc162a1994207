#include "localizer/geometry/tum.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

bool ParseDouble(const std::string& token, double* value) {
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

}  // namespace

std::string FormatTumLine(const StampedPose& pose) {
  const Eigen::Vector3d& t = pose.world_from_cam.translation;
  const Eigen::Quaterniond q = pose.has_rotation
                                   ? pose.world_from_cam.rotation
                                   : Eigen::Quaterniond::Identity();
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%.6f %.9f %.9f %.9f %.12f %.12f %.12f %.12f", pose.t, t.x(),
                t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return buffer;
}

std::optional<StampedPose> ParseTumLine(const std::string& line,
                                        std::string* why) {
  auto fail = [why](const std::string& reason) -> std::optional<StampedPose> {
    if (why != nullptr) *why = reason;
    return std::nullopt;
  };
  std::istringstream in(line);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    double v = 0.0;
    if (!ParseDouble(token, &v)) return fail("'" + token + "' is not a number");
    if (!std::isfinite(v)) return fail("value '" + token + "' is not finite");
    values.push_back(v);
  }
  if (values.size() != 4 && values.size() != 8) {
    return fail(
        "expected 8 values (t tx ty tz qx qy qz qw) or 4 (t tx ty tz), got " +
        std::to_string(values.size()));
  }
  StampedPose pose;
  pose.t = values[0];
  const Eigen::Vector3d translation(values[1], values[2], values[3]);
  if (values.size() == 4) {
    pose.has_rotation = false;
    pose.world_from_cam = Rigid3d(Eigen::Quaterniond::Identity(), translation);
    return pose;
  }
  const Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    return fail("quaternion norm " + std::to_string(q.norm()) + " is not 1");
  }
  pose.world_from_cam = Rigid3d(q, translation);  // Normalises.
  return pose;
}

Trajectory ReadTum(const std::filesystem::path& path) {
  const std::string contents = ReadFile(path);
  std::string first_line = contents.substr(0, contents.find('\n'));
  first_line.erase(first_line.find_last_not_of(" \t\r") + 1);
  const bool position_only = first_line == kPositionOnlyLine;
  Trajectory trajectory;
  for (const auto& [number, line] : DataLines(contents)) {
    std::string why;
    std::optional<StampedPose> pose = ParseTumLine(line, &why);
    if (!pose)
      throw FileError(path.string(),
                      "line " + std::to_string(number) + ": " + why);
    if (position_only) {
      pose->has_rotation = false;
      pose->world_from_cam.rotation = Eigen::Quaterniond::Identity();
    }
    trajectory.push_back(*pose);
  }
  return trajectory;
}

void WriteTum(const std::filesystem::path& path, const Trajectory& trajectory,
              const std::string& header) {
  const auto without_rotation =
      std::count_if(trajectory.begin(), trajectory.end(),
                    [](const StampedPose& p) { return !p.has_rotation; });
  if (without_rotation > 0 &&
      without_rotation < static_cast<std::ptrdiff_t>(trajectory.size())) {
    throw ConfigError(path.string() + ": " + std::to_string(without_rotation) +
                      " of " + std::to_string(trajectory.size()) +
                      " poses have no rotation; a TUM file is either "
                      "position-only or has every rotation");
  }
  std::string contents;
  if (without_rotation > 0) contents += std::string(kPositionOnlyLine) + "\n";
  if (!header.empty()) {
    std::istringstream lines(header);
    std::string line;
    while (std::getline(lines, line)) contents += "# " + line + "\n";
  }
  for (const StampedPose& pose : trajectory)
    contents += FormatTumLine(pose) + "\n";
  WriteFileAtomic(path, contents);
}

}  // namespace vl
