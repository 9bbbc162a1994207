#pragma once

#include <map>
#include <string>
#include <vector>

#include "localizer/features/keypoints.h"
#include "localizer/model/model.h"
#include "localizer/sfm/reconstruction.h"

namespace vl {

enum class DescriptorMode {
  kAll,   // Every observation's descriptor.
  kMean,  // One mean descriptor per point.
};

// "all" or "mean"; throws ConfigError otherwise.
DescriptorMode ParseDescriptorMode(const std::string& text);
std::string DescriptorModeName(DescriptorMode mode);

struct CompressionOptions {
  int min_frames = 1;  // Drop points seen in fewer frames (frames, >= 1).
  DescriptorMode descriptors = DescriptorMode::kAll;

  void Check() const;
};

// One row of the storage table: what a model would hold and weigh.
struct StorageRow {
  std::string name;  // e.g. "all/all", ">=10/mean".
  long points = 0;
  long descriptors = 0;
  long bytes = 0;  // Payload bytes of points and descriptors.
};

// The storage table of the reference work: every point with every descriptor,
// points seen in >= N frames with every descriptor, and >= N with one mean
// descriptor each.
struct StorageTable {
  int min_frames = 1;
  StorageRow all_all;
  StorageRow min_all;
  StorageRow min_mean;

  // all/all bytes over >=N/mean bytes (0 when the latter is empty).
  double CompressionRatio() const;
};

struct CompressionResult {
  // Points, observation counts, descriptors and ids of the kept points, ready
  // for a Model (its other fields are left to the caller).
  std::vector<Eigen::Vector3d> points;
  std::vector<uint32_t> observations;
  DescriptorMatrix descriptors;
  std::vector<uint32_t> descriptor_point;
  // Index into Reconstruction::points of each kept point.
  std::vector<int> source_point;
  StorageTable table;
  // histogram[k] = reconstructed points seen in k distinct frames (before
  // filtering); for the observations-per-point CDF.
  std::vector<long> observation_histogram;
  long dropped_points = 0;
  long missing_descriptors = 0;  // Track elements without features.
};

// Payload bytes of a model's points and descriptors (see model.h).
long StorageBytes(long points, long descriptors);

// Keeps points seen in >= min_frames distinct frames and their descriptors
// (every observation's, or the per-point mean, rounded). `features` holds the
// features of every frame in the tracks, by frame index; a track element whose
// frame or keypoint is missing is skipped and counted.
CompressionResult CompressReconstruction(
    const Reconstruction& reconstruction,
    const std::map<int, FrameFeatures>& features,
    const CompressionOptions& options);

}  // namespace vl
