#include "localizer/model/compression.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <spdlog/spdlog.h>

#include "localizer/base/error.h"

namespace vl {

DescriptorMode ParseDescriptorMode(const std::string& text) {
  if (text == "all") return DescriptorMode::kAll;
  if (text == "mean") return DescriptorMode::kMean;
  throw ConfigError("descriptors must be 'all' or 'mean', not '" + text + "'");
}

std::string DescriptorModeName(DescriptorMode mode) {
  return mode == DescriptorMode::kAll ? "all" : "mean";
}

void CompressionOptions::Check() const {
  CheckOption(min_frames >= 1,
              "min_frames must be >= 1, not " + std::to_string(min_frames));
}

double StorageTable::CompressionRatio() const {
  return min_mean.bytes > 0 ? static_cast<double>(all_all.bytes) /
                                  static_cast<double>(min_mean.bytes)
                            : 0.0;
}

long StorageBytes(long points, long descriptors) {
  return points * static_cast<long>(kModelBytesPerPoint) +
         descriptors * static_cast<long>(kModelBytesPerDescriptor);
}

namespace {

// Appends the descriptor rows of a point's track elements that have features
// to `rows`; returns the number of distinct frames that saw the point.
std::size_t DescriptorRows(const ReconstructedPoint& point,
                           const std::map<int, FrameFeatures>& features,
                           std::vector<const uint8_t*>* rows) {
  std::set<int> frames;
  for (const TrackElement& e : point.track) {
    frames.insert(e.frame_index);
    const auto it = features.find(e.frame_index);
    if (it == features.end() || e.keypoint_index < 0 ||
        e.keypoint_index >= it->second.descriptors.rows()) {
      continue;
    }
    rows->push_back(it->second.descriptors.row(e.keypoint_index).data());
  }
  return frames.size();
}

// Pass 1: which points survive and how many descriptor rows each brings (-1:
// dropped), so that the descriptor matrix is allocated once; fills the
// storage table's counts, the histogram and the drop counts.
std::vector<long> CountKeptRows(const Reconstruction& reconstruction,
                                const std::map<int, FrameFeatures>& features,
                                const CompressionOptions& options,
                                CompressionResult* result) {
  StorageTable& table = result->table;
  std::vector<long> kept_rows(reconstruction.points.size(), 0);
  for (std::size_t p = 0; p < reconstruction.points.size(); ++p) {
    std::vector<const uint8_t*> rows;
    const std::size_t seen =
        DescriptorRows(reconstruction.points[p], features, &rows);
    result->missing_descriptors +=
        static_cast<long>(reconstruction.points[p].track.size() - rows.size());
    if (result->observation_histogram.size() <= seen) {
      result->observation_histogram.resize(seen + 1, 0);
    }
    ++result->observation_histogram[seen];
    ++table.all_all.points;
    table.all_all.descriptors += static_cast<long>(rows.size());
    if (static_cast<int>(seen) < options.min_frames || rows.empty()) {
      ++result->dropped_points;
      kept_rows[p] = -1;
      continue;
    }
    ++table.min_all.points;
    table.min_all.descriptors += static_cast<long>(rows.size());
    ++table.min_mean.points;
    ++table.min_mean.descriptors;
    kept_rows[p] = options.descriptors == DescriptorMode::kAll
                       ? static_cast<long>(rows.size())
                       : 1;
  }
  return kept_rows;
}

// One descriptor per point: the rounded mean of its rows, into row `next`.
void PutMeanDescriptor(const std::vector<const uint8_t*>& rows,
                       Eigen::Index next, DescriptorMatrix* descriptors) {
  for (int d = 0; d < kDescriptorDim; ++d) {
    double sum = 0.0;
    for (const uint8_t* row : rows) sum += row[d];
    (*descriptors)(next, d) = static_cast<uint8_t>(std::clamp(
        std::lround(sum / static_cast<double>(rows.size())), 0L, 255L));
  }
}

// Pass 2: the kept points, and their descriptors copied or averaged.
void CopyKeptPoints(const Reconstruction& reconstruction,
                    const std::map<int, FrameFeatures>& features,
                    const CompressionOptions& options,
                    const std::vector<long>& kept_rows,
                    CompressionResult* result) {
  long total_rows = 0;
  for (long rows : kept_rows) total_rows += std::max(rows, 0L);
  result->descriptors.resize(total_rows, kDescriptorDim);
  result->descriptor_point.reserve(total_rows);
  Eigen::Index next = 0;
  std::vector<const uint8_t*> rows;
  for (std::size_t p = 0; p < reconstruction.points.size(); ++p) {
    if (kept_rows[p] < 0) continue;
    const ReconstructedPoint& point = reconstruction.points[p];
    rows.clear();
    const std::size_t seen = DescriptorRows(point, features, &rows);
    const uint32_t id = static_cast<uint32_t>(result->points.size());
    result->points.push_back(point.xyz);
    result->observations.push_back(static_cast<uint32_t>(seen));
    result->source_point.push_back(static_cast<int>(p));
    if (options.descriptors == DescriptorMode::kAll) {
      for (const uint8_t* row : rows) {
        std::copy(row, row + kDescriptorDim,
                  result->descriptors.row(next++).data());
        result->descriptor_point.push_back(id);
      }
    } else {
      PutMeanDescriptor(rows, next++, &result->descriptors);
      result->descriptor_point.push_back(id);
    }
  }
}

}  // namespace

CompressionResult CompressReconstruction(
    const Reconstruction& reconstruction,
    const std::map<int, FrameFeatures>& features,
    const CompressionOptions& options) {
  options.Check();
  CompressionResult result;
  StorageTable& table = result.table;
  table.min_frames = options.min_frames;
  const std::string n = std::to_string(options.min_frames);
  table.all_all.name = "all/all";
  table.min_all.name = ">=" + n + "/all";
  table.min_mean.name = ">=" + n + "/mean";
  const std::vector<long> kept_rows =
      CountKeptRows(reconstruction, features, options, &result);
  CopyKeptPoints(reconstruction, features, options, kept_rows, &result);
  for (StorageRow* row : {&table.all_all, &table.min_all, &table.min_mean}) {
    row->bytes = StorageBytes(row->points, row->descriptors);
  }
  if (result.missing_descriptors > 0) {
    spdlog::warn("compression: {} track elements had no features",
                 result.missing_descriptors);
  }
  return result;
}

}  // namespace vl
