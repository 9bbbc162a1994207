#include "localizer/geometry/trajectory_io.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

// The blank-separated tokens of `line`, each with its offset in the line.
std::vector<std::pair<std::size_t, std::string>> Tokens(
    const std::string& line) {
  std::vector<std::pair<std::size_t, std::string>> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    const std::size_t begin = line.find_first_not_of(" \t\r", i);
    if (begin == std::string::npos) break;
    std::size_t end = line.find_first_of(" \t\r", begin);
    if (end == std::string::npos) end = line.size();
    tokens.emplace_back(begin, line.substr(begin, end - begin));
    i = end;
  }
  return tokens;
}

// The values of tokens [first, end); throws FileError naming the token.
std::vector<double> Numbers(
    const std::vector<std::pair<std::size_t, std::string>>& tokens,
    std::size_t first, const std::string& where) {
  std::vector<double> values;
  for (std::size_t i = first; i < tokens.size(); ++i) {
    const std::optional<double> v = ParseSingleNumber(tokens[i].second);
    if (!v) {
      throw FileError(where, "'" + tokens[i].second + "' is not a number");
    }
    values.push_back(*v);
  }
  return values;
}

std::string Where(const std::filesystem::path& path, int line) {
  return path.string() + ": line " + std::to_string(line);
}

// A named pose of a file keyed by image name; throws FileError at `where`
// for a non-unit quaternion.
StampedPose NamedPose(const std::string& name, const Eigen::Quaterniond& q,
                      const Eigen::Vector3d& translation,
                      const std::string& where, std::size_t index) {
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    throw FileError(
        where, "quaternion norm " + std::to_string(q.norm()) + " is not 1");
  }
  StampedPose pose;
  pose.t = static_cast<double>(index);
  pose.name = name;
  pose.world_from_cam = Rigid3d(q, translation).Inverse();
  return pose;
}

// cam_from_world of a pose as `qw qx qy qz tx ty tz`, COLMAP's order.
std::string CamFromWorldText(const std::filesystem::path& path,
                             const StampedPose& pose) {
  if (pose.name.empty() || !pose.has_rotation) {
    throw ConfigError(path.string() +
                      ": a file keyed by image name needs an image name and "
                      "a rotation for every pose");
  }
  const Rigid3d cam_from_world = pose.world_from_cam.Inverse();
  const Eigen::Quaterniond& q = cam_from_world.rotation;
  const Eigen::Vector3d& t = cam_from_world.translation;
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%.12f %.12f %.12f %.12f %.9f %.9f %.9f", q.w(), q.x(), q.y(),
                q.z(), t.x(), t.y(), t.z());
  return buffer;
}

}  // namespace

Trajectory ReadKitti(const std::filesystem::path& path,
                     const std::vector<double>& times) {
  Trajectory trajectory;
  for (const auto& [number, line] : DataLines(ReadFile(path))) {
    const std::string where = Where(path, number);
    const std::vector<double> v = Numbers(Tokens(line), 0, where);
    if (v.size() != 12) {
      throw FileError(where, "expected the 12 values of a 3x4 pose, got " +
                                 std::to_string(v.size()));
    }
    Eigen::Matrix3d r;
    r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-3 ||
        r.determinant() < 0.0) {
      throw FileError(where, "the 3x3 part is not a rotation");
    }
    StampedPose pose;
    pose.t = static_cast<double>(trajectory.size());
    pose.world_from_cam = Rigid3d(r, Eigen::Vector3d(v[3], v[7], v[11]));
    trajectory.push_back(pose);
  }
  if (!times.empty()) {
    if (times.size() != trajectory.size()) {
      throw FileError(path.string(),
                      std::to_string(trajectory.size()) + " poses but " +
                          std::to_string(times.size()) + " times");
    }
    for (std::size_t i = 0; i < times.size(); ++i) trajectory[i].t = times[i];
  }
  return trajectory;
}

void WriteKitti(const std::filesystem::path& path, const Trajectory& trajectory,
                const std::filesystem::path& times_path) {
  std::string poses, times;
  char buffer[64];
  for (const StampedPose& pose : trajectory) {
    const Eigen::Matrix<double, 3, 4> m =
        pose.has_rotation ? pose.world_from_cam.Matrix3x4()
                          : Rigid3d(Eigen::Quaterniond::Identity(),
                                    pose.world_from_cam.translation)
                                .Matrix3x4();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) {
        std::snprintf(buffer, sizeof(buffer), "%s%.9f",
                      row + col == 0 ? "" : " ", m(row, col));
        poses += buffer;
      }
    }
    poses += "\n";
    std::snprintf(buffer, sizeof(buffer), "%.6f\n", pose.t);
    times += buffer;
  }
  WriteFileAtomic(path, poses);
  if (!times_path.empty()) WriteFileAtomic(times_path, times);
}

Trajectory ReadVisualLocalizationResults(const std::filesystem::path& path) {
  Trajectory trajectory;
  std::set<std::string> names;
  for (const auto& [number, line] : DataLines(ReadFile(path))) {
    const std::string where = Where(path, number);
    const auto tokens = Tokens(line);
    if (tokens.size() < 8) {
      throw FileError(where, "expected `name qw qx qy qz tx ty tz`, got " +
                                 std::to_string(tokens.size()) + " fields");
    }
    // Everything before the last 7 values is the name, blanks and all.
    const std::size_t first_value = tokens.size() - 7;
    std::string name = line.substr(0, tokens[first_value].first);
    name.erase(name.find_last_not_of(" \t") + 1);
    name.erase(0, name.find_first_not_of(" \t"));
    const std::vector<double> v = Numbers(tokens, first_value, where);
    if (!names.insert(name).second) {
      throw FileError(where, "image '" + name + "' is given twice");
    }
    trajectory.push_back(
        NamedPose(name, Eigen::Quaterniond(v[0], v[1], v[2], v[3]),
                  Eigen::Vector3d(v[4], v[5], v[6]), where, trajectory.size()));
  }
  return trajectory;
}

void WriteVisualLocalizationResults(const std::filesystem::path& path,
                                    const Trajectory& trajectory) {
  std::string contents;
  for (const StampedPose& pose : trajectory) {
    contents += pose.name + " " + CamFromWorldText(path, pose) + "\n";
  }
  WriteFileAtomic(path, contents);
}

Trajectory ReadColmapImages(const std::filesystem::path& images_txt) {
  Trajectory trajectory;
  std::set<std::string> names;
  std::istringstream in(ReadFile(images_txt));
  std::string line;
  int number = 0;
  bool points_line = false;  // Each image's pose line is followed by one.
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!points_line && (line.empty() || line[0] == '#')) continue;
    if (points_line) {
      points_line = false;
      continue;
    }
    const std::string where = Where(images_txt, number);
    const auto tokens = Tokens(line);
    if (tokens.size() < 10) {
      throw FileError(where,
                      "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    }
    // QW..TZ and CAMERA_ID; IMAGE_ID is not needed.
    const std::vector<double> v =
        Numbers(decltype(tokens)(tokens.begin(), tokens.begin() + 9), 1, where);
    // The name is the rest of the line, blanks and all.
    std::string name = line.substr(tokens[9].first);
    name.erase(name.find_last_not_of(" \t") + 1);
    if (!names.insert(name).second) {
      throw FileError(where, "image '" + name + "' is given twice");
    }
    trajectory.push_back(
        NamedPose(name, Eigen::Quaterniond(v[0], v[1], v[2], v[3]),
                  Eigen::Vector3d(v[4], v[5], v[6]), where, trajectory.size()));
    points_line = true;
  }
  return trajectory;
}

void WriteColmapImages(const std::filesystem::path& images_txt,
                       const Trajectory& trajectory) {
  std::string contents =
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n";
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    contents += std::to_string(i + 1) + " " +
                CamFromWorldText(images_txt, trajectory[i]) + " 1 " +
                trajectory[i].name + "\n\n";
  }
  WriteFileAtomic(images_txt, contents);
}

TrajectoryFormat ParseTrajectoryFormat(const std::string& name) {
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "colmap") return TrajectoryFormat::kColmap;
  if (name == "vlnet") return TrajectoryFormat::kVisualLocalization;
  throw ConfigError("unknown trajectory format '" + name +
                    "' (tum, kitti, colmap or vlnet)");
}

std::string TrajectoryFormatName(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum:
      return "tum";
    case TrajectoryFormat::kKitti:
      return "kitti";
    case TrajectoryFormat::kColmap:
      return "colmap";
    case TrajectoryFormat::kVisualLocalization:
      return "vlnet";
  }
  return "tum";
}

std::filesystem::path KittiTimesPath(const std::filesystem::path& path) {
  std::filesystem::path times = path;
  return times.replace_extension(".times.txt");
}

void WriteTrajectory(const std::filesystem::path& path,
                     const Trajectory& trajectory, TrajectoryFormat format,
                     const std::string& header) {
  switch (format) {
    case TrajectoryFormat::kTum:
      WriteTum(path, trajectory, header);
      return;
    case TrajectoryFormat::kKitti:
      WriteKitti(path, trajectory, KittiTimesPath(path));
      return;
    case TrajectoryFormat::kColmap:
      WriteColmapImages(path, trajectory);
      return;
    case TrajectoryFormat::kVisualLocalization:
      WriteVisualLocalizationResults(path, trajectory);
      return;
  }
}

}  // namespace vl
