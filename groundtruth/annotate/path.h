#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace vl::annotate {

// A polyline parameterised by distance along it (arc length, metres).
class Polyline {
 public:
  Polyline() = default;
  // Consecutive duplicate vertices are dropped.
  explicit Polyline(std::vector<Eigen::Vector3d> vertices);

  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  // Arc length at each vertex; cumulative()[0] == 0.
  const std::vector<double>& cumulative() const { return cumulative_; }
  double length() const {
    return cumulative_.empty() ? 0.0 : cumulative_.back();
  }
  // The point at `distance` metres from the start, extrapolated along the end
  // segments beyond [0, length()].
  Eigen::Vector3d PointAt(double distance) const;
  // Distance along the polyline of the point on it closest to `p`.
  double Project(const Eigen::Vector3d& p) const;

 private:
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<double> cumulative_;
};

// path.csv: a header line, then `x,y,z` rows (world metres). Throws FileError
// naming the file and line; at least two distinct vertices are required.
Polyline ReadPathCsv(const std::filesystem::path& path);

}  // namespace vl::annotate
