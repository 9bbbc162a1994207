#include "groundtruth/annotate/export.h"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geo/geodesy.h"

namespace vl::annotate {

void ExportOptions::Check() const {
  CheckOption(std::isfinite(epoch_s) && epoch_s >= 0,
              "export: epoch_s must be >= 0");
}

void ExportTrack(const Trajectory& trajectory, const GeoPoint& origin,
                 const std::filesystem::path& out, TrackFormat format,
                 const ExportOptions& options) {
  options.Check();
  CheckGeoPoint(origin, "origin");
  CheckOption(!trajectory.empty(), "export: the trajectory has no poses");
  const EnuFrame enu(origin);
  std::vector<GeoPoint> geo;
  for (const auto& pose : trajectory)
    geo.push_back(enu.ToGeo(pose.world_from_cam.translation));

  switch (format) {
    case TrackFormat::kGpx: {
      GpxTrack track;
      track.name = options.name;
      for (std::size_t i = 0; i < geo.size(); ++i) {
        track.points.push_back({geo[i], options.epoch_s + trajectory[i].t});
      }
      WriteGpx(out, track);
      return;
    }
    case TrackFormat::kGeoJson: {
      nlohmann::json coords = nlohmann::json::array(),
                     times = nlohmann::json::array();
      for (std::size_t i = 0; i < geo.size(); ++i) {
        coords.push_back(
            {geo[i].lon, geo[i].lat, geo[i].alt});  // GeoJSON order.
        times.push_back(trajectory[i].t);
      }
      const nlohmann::json feature = {
          {"type", "Feature"},
          {"geometry", {{"type", "LineString"}, {"coordinates", coords}}},
          {"properties", {{"name", options.name}, {"t", times}}}};
      const nlohmann::json collection = {{"type", "FeatureCollection"},
                                         {"features", {feature}}};
      WriteFileAtomic(out, collection.dump() + "\n");
      return;
    }
    case TrackFormat::kKml: {
      pugi::xml_document doc;
      auto decl = doc.append_child(pugi::node_declaration);
      decl.append_attribute("version") = "1.0";
      decl.append_attribute("encoding") = "UTF-8";
      auto kml = doc.append_child("kml");
      kml.append_attribute("xmlns") = "http://www.opengis.net/kml/2.2";
      auto placemark = kml.append_child("Document").append_child("Placemark");
      placemark.append_child("name").text() = options.name.c_str();
      auto line = placemark.append_child("LineString");
      line.append_child("altitudeMode").text() = "absolute";
      std::ostringstream text;
      text.precision(10);
      for (const auto& g : geo)
        text << g.lon << ',' << g.lat << ',' << g.alt << ' ';
      line.append_child("coordinates").text() = text.str().c_str();
      std::ostringstream xml;
      doc.save(xml, "  ");
      WriteFileAtomic(out, xml.str());
      return;
    }
  }
}

}  // namespace vl::annotate
