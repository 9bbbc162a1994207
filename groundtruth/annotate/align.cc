#include "groundtruth/annotate/align.h"

#include <cmath>
#include <sstream>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geo/lat_lon_argument.h"

namespace vl::annotate {

void AlignOptions::Check() const {
  sim3.Check();
  CheckOption(warn_residual_m > 0, "align: warn_residual_m must be > 0");
  CheckOption(duplicate_m >= 0, "align: duplicate_m must be >= 0");
}

Alignment AlignToGeo(const std::vector<ControlPoint>& points,
                     const std::optional<GeoPoint>& origin,
                     const AlignOptions& options) {
  options.Check();
  Alignment result;
  if (points.size() < 3) {
    result.error =
        "need at least 3 control points, have " + std::to_string(points.size());
    return result;
  }
  if (origin) {
    result.origin = *origin;
  } else {
    for (const auto& p : points) {
      result.origin.lat += p.geo.lat / points.size();
      result.origin.lon += p.geo.lon / points.size();
      result.origin.alt += p.geo.alt / points.size();
    }
  }
  const EnuFrame enu(result.origin);
  std::vector<Eigen::Vector3d> src, dst;
  for (const auto& p : points) {
    src.push_back(p.xyz);
    dst.push_back(enu.ToEnu(p.geo));
    result.ids.push_back(p.id);
  }
  // Name duplicates here: the estimator only knows indices.
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const bool same_model = (src[i] - src[j]).norm() <= options.duplicate_m;
      const bool same_geo = (dst[i] - dst[j]).norm() <= options.duplicate_m;
      if (points[i].id == points[j].id || same_model || same_geo) {
        result.error = "control points '" + points[i].id + "' and '" +
                       points[j].id + "' are duplicates (same " +
                       (points[i].id == points[j].id ? "id"
                        : same_model                 ? "model position"
                                                     : "WGS84 position") +
                       ")";
        return result;
      }
    }
  }
  const Sim3Result fit = EstimateSim3(src, dst, options.sim3);
  if (!fit.ok()) {
    result.error = fit.status == Sim3Result::Status::kCollinear
                       ? "control points are (nearly) collinear, which leaves "
                         "the rotation "
                         "about their line free: add a point off the line (" +
                             fit.message + ")"
                       : fit.message;
    return result;
  }
  result.ok = true;
  result.enu_from_model = fit.dst_from_src;
  result.residuals_m = fit.residuals_m;
  result.rms_m = fit.rms_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (fit.residuals_m[i] > options.warn_residual_m) {
      std::ostringstream w;
      w.precision(3);
      w << "control point '" << points[i].id << "' has a residual of "
        << fit.residuals_m[i] << " m (over " << options.warn_residual_m
        << " m): check its coordinates";
      result.warnings.push_back(w.str());
      spdlog::warn("align: {}", w.str());
    }
  }
  return result;
}

void WriteAlignJson(const std::filesystem::path& path, const Alignment& a) {
  const Eigen::Matrix3d r = a.enu_from_model.rotation.toRotationMatrix();
  nlohmann::json j;
  j["scale"] = a.enu_from_model.scale;
  j["rotation"] = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    j["rotation"].push_back({r(i, 0), r(i, 1), r(i, 2)});
  const Eigen::Vector3d& t = a.enu_from_model.translation;
  j["translation"] = {t.x(), t.y(), t.z()};
  j["origin"] = {
      {"lat", a.origin.lat}, {"lon", a.origin.lon}, {"alt", a.origin.alt}};
  j["ids"] = a.ids;
  j["residuals_m"] = a.residuals_m;
  j["rms_m"] = a.rms_m;
  WriteFileAtomic(path, j.dump(2) + "\n");
}

GeoPoint ParseGeoPoint(const std::string& text) {
  const LatLonArgument parsed = ParseLatLon(text, "origin", true);
  if (!parsed.third)
    throw UsageError("origin: expected LAT,LON,ALT, got '" + text + "'");
  return GeoPoint{parsed.point.lat, parsed.point.lon, *parsed.third};
}

}  // namespace vl::annotate
