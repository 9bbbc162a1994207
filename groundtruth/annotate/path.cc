#include "groundtruth/annotate/path.h"

#include <algorithm>
#include <limits>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"

namespace vl::annotate {

Polyline::Polyline(std::vector<Eigen::Vector3d> vertices) {
  for (const auto& v : vertices) {
    if (!vertices_.empty() && (v - vertices_.back()).norm() < 1e-9) continue;
    cumulative_.push_back(
        vertices_.empty() ? 0.0
                          : cumulative_.back() + (v - vertices_.back()).norm());
    vertices_.push_back(v);
  }
}

Eigen::Vector3d Polyline::PointAt(double distance) const {
  if (vertices_.empty()) return Eigen::Vector3d::Zero();
  if (vertices_.size() == 1) return vertices_[0];
  // Segment i spans [cumulative_[i], cumulative_[i + 1]].
  const auto it =
      std::upper_bound(cumulative_.begin(), cumulative_.end(), distance);
  std::size_t i =
      static_cast<std::size_t>(std::max<long>(0, it - cumulative_.begin() - 1));
  i = std::min(i, vertices_.size() - 2);
  const double span = cumulative_[i + 1] - cumulative_[i];
  const double f = (distance - cumulative_[i]) / span;
  return vertices_[i] + f * (vertices_[i + 1] - vertices_[i]);
}

double Polyline::Project(const Eigen::Vector3d& p) const {
  if (vertices_.size() < 2) return 0.0;
  double best = 0.0, best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < vertices_.size(); ++i) {
    const Eigen::Vector3d d = vertices_[i + 1] - vertices_[i];
    const double f =
        std::clamp((p - vertices_[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double d2 = (vertices_[i] + f * d - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = cumulative_[i] + f * (cumulative_[i + 1] - cumulative_[i]);
    }
  }
  return best;
}

Polyline ReadPathCsv(const std::filesystem::path& path) {
  const CsvTable table = ReadCsv(path);
  table.RequireColumns({"x", "y", "z"});
  const int x = table.Column("x"), y = table.Column("y"), z = table.Column("z");
  std::vector<Eigen::Vector3d> vertices;
  for (const auto& row : table.rows()) {
    vertices.emplace_back(table.Number(row, x), table.Number(row, y),
                          table.Number(row, z));
  }
  Polyline line(std::move(vertices));
  if (line.vertices().size() < 2) {
    throw FileError(path.string(), "a path needs at least two distinct points");
  }
  return line;
}

}  // namespace vl::annotate
