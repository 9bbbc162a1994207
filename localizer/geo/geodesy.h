#pragma once

#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/geo/geo_point.h"

namespace vl {

// WGS84 <-> local East-North-Up (metres) about an origin, on GeographicLib's
// LocalCartesian (exact, not a flat-earth approximation).
class EnuFrame {
 public:
  explicit EnuFrame(const GeoPoint& origin);
  ~EnuFrame();
  EnuFrame(const EnuFrame&);
  EnuFrame& operator=(const EnuFrame&);

  const GeoPoint& origin() const { return origin_; }
  Eigen::Vector3d ToEnu(const GeoPoint& p) const;
  GeoPoint ToGeo(const Eigen::Vector3d& enu) const;

 private:
  struct Impl;
  GeoPoint origin_;
  std::unique_ptr<Impl> impl_;
};

struct GpxPoint {
  GeoPoint position;
  double t = 0.0;  // Seconds since the Unix epoch (UTC), fractional.
  // The fix's reported accuracy, where the file has it; NaN otherwise.
  double hdop = std::numeric_limits<double>::quiet_NaN();  // <hdop>, unitless.
  // Horizontal accuracy, metres: an <extensions> element named `accuracy`
  // or `hacc` (any namespace prefix), as phone loggers write it.
  double accuracy_m = std::numeric_limits<double>::quiet_NaN();
};

struct GpxTrack {
  std::string name;
  std::vector<GpxPoint> points;
};

// GPX 1.1 track (trk/trkseg/trkpt with lat, lon, ele, time, and optional
// hdop and accuracy extension). Read accepts every trkseg of the first trk,
// whose times must rise from fix to fix; errors name the file and the
// element. Write writes each one that is set.
GpxTrack ReadGpx(const std::filesystem::path& path);
void WriteGpx(const std::filesystem::path& path, const GpxTrack& track);

// Unix seconds (UTC) as ISO 8601 with milliseconds, "YYYY-MM-DDTHH:MM:SS.mmmZ"
// (GPX times, a container's creation_time).
std::string FormatIsoTime(double unix_s);

}  // namespace vl
