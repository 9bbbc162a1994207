#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/geo/control_points.h"
#include "localizer/geo/geo_point.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/geometry/similarity.h"

namespace vl::annotate {

struct AlignOptions {
  Sim3Options sim3;  // Closed form + Huber refinement settings.
  double warn_residual_m =
      0.5;  // Residuals above this are warned about (metres).
  double duplicate_m =
      1e-3;  // Control points closer than this are duplicates (metres).
  void Check() const;  // Throws ConfigError.
};

struct Alignment {
  bool ok = false;
  std::string
      error;        // Why no transform: too few, duplicate or collinear points.
  GeoPoint origin;  // ENU origin.
  Sim3d enu_from_model;  // enu = s R p + t.
  std::vector<std::string> ids;
  std::vector<double> residuals_m;  // Per point, metres (ENU).
  double rms_m = 0.0;
  std::vector<std::string> warnings;  // Points with large residuals, by id.
};

// The similarity from model coordinates to local ENU metres about `origin`
// (or the points' mean position when not given), robustly fitted.
Alignment AlignToGeo(const std::vector<ControlPoint>& points,
                     const std::optional<GeoPoint>& origin,
                     const AlignOptions& options);

// docs/outputs.md's align JSON, atomically.
void WriteAlignJson(const std::filesystem::path& path,
                    const Alignment& alignment);

// Parses "LAT,LON,ALT"; throws UsageError for malformed text and ConfigError
// for values out of range.
GeoPoint ParseGeoPoint(const std::string& text);

}  // namespace vl::annotate
