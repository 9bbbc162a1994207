#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/features/keypoints.h"
#include "localizer/geo/geo_point.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl {

// A named place in the model (e.g. "entrance"), from `vl-build --locations`.
struct NamedLocation {
  int id = 0;
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // World frame, metres.
};

// A mapped survey frame: kept so that a localizer can seed its search and a
// report can draw the survey path.
struct ModelFrame {
  int frame_index = 0;     // In the survey video.
  double timestamp = 0.0;  // Seconds from the survey start.
  Rigid3d cam_from_model;  // Pose in the model frame.
};

// How a model was made; settings_json is free-form JSON text (the build
// options) so that new settings need no format change.
struct ModelProvenance {
  std::string tool_version;  // e.g. "vl-build 0.1.0".
  std::string dataset;       // Manifest path or dataset name.
  std::string created_utc;   // ISO 8601.
  std::string settings_json;
};

// A localization model: the sparse 3D points of a survey with the SIFT
// descriptors that identify them. Points are stored in the reconstruction's
// own frame; world_from_model maps them to the world (local ENU about
// geo_origin when the model is Earth-aligned), so that re-aligning a model
// (vl-annotate align) rewrites one transform.
struct Model {
  // The survey camera: the dataset's, or as the mapper refined it
  // (source "self-calibration").
  Camera camera;
  std::vector<Eigen::Vector3d> points;     // Model frame.
  std::vector<uint32_t> observations;      // Frames that saw each point.
  DescriptorMatrix descriptors;            // One row per descriptor.
  std::vector<uint32_t> descriptor_point;  // Point index of each row.
  Sim3d world_from_model;
  std::optional<GeoPoint> geo_origin;
  std::vector<NamedLocation> locations;
  std::vector<ModelFrame> frames;
  ModelProvenance provenance;

  Eigen::Vector3d WorldPoint(std::size_t i) const {
    return world_from_model * points[i];
  }
  // Throws ConfigError if the arrays disagree in size or a descriptor names a
  // point that does not exist.
  void CheckConsistent() const;
};

// The .vlm format, version kModelVersion, little-endian:
//   "VLMODEL\0" (8 bytes) | u32 version | u32 reserved | u64 payload bytes |
//   u32 CRC-32 (IEEE) of the payload | payload.
// The payload holds, in order: camera, Sim3, geo origin, points (xyz f64 x3,
// observations u32), descriptors (u32 point id, 128 bytes), locations,
// frames and provenance strings (docs/model.md). Version 2 added the
// camera's rational terms, source and RMS, version 3 its rolling shutter;
// versions 1 and 2 still load.
constexpr uint32_t kModelVersion = 3;
constexpr uint32_t kOldestModelVersion = 1;
constexpr std::size_t kModelHeaderBytes = 8 + 4 + 4 + 8 + 4;
// Payload bytes per point and per descriptor (for the storage table).
constexpr std::size_t kModelBytesPerPoint = 3 * 8 + 4;
constexpr std::size_t kModelBytesPerDescriptor = 4 + kDescriptorDim;

// The file's bytes. Throws ConfigError for an inconsistent model.
std::string SerializeModel(const Model& model);
// Parses a file's bytes; `name` is used in errors. Throws FileError saying
// whether the data is truncated, has the wrong magic, an unsupported version,
// a checksum mismatch or an inconsistent payload.
Model ParseModel(const std::string& bytes, const std::string& name);

// Atomic (temporary file + rename): a failure leaves no partial model.
void SaveModel(const std::filesystem::path& path, const Model& model);
Model LoadModel(const std::filesystem::path& path);

// CRC-32 (IEEE 802.3, as zlib's crc32) of `size` bytes.
uint32_t Crc32(const void* data, std::size_t size, uint32_t crc = 0);

}  // namespace vl
