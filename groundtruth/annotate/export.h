#pragma once

#include <filesystem>
#include <string>

#include "localizer/geo/geo_point.h"
#include "localizer/geometry/tum.h"

namespace vl::annotate {

enum class TrackFormat { kGpx, kGeoJson, kKml };

struct ExportOptions {
  std::string name = "vl trajectory";  // Track name in the file.
  double epoch_s =
      0.0;  // Unix time (UTC seconds) of the video's t = 0, for GPX times.
  void Check() const;  // Throws ConfigError.
};

// Writes the camera centres of a TUM trajectory (local ENU about `origin`) as
// a GPX track, a GeoJSON LineString Feature or a KML LineString Placemark,
// atomically. Throws ConfigError for an empty trajectory.
void ExportTrack(const Trajectory& trajectory, const GeoPoint& origin,
                 const std::filesystem::path& out, TrackFormat format,
                 const ExportOptions& options = {});

}  // namespace vl::annotate
