#include "localizer/geo/geodesy.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <pugixml.hpp>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

// "YYYY-MM-DDThh:mm:ss[.fff](Z|+hh:mm|-hh:mm)" to Unix seconds; false if
// malformed.
bool ParseIsoTime(const std::string& text, double* t) {
  int year, month, day, hour, minute, consumed = 0;
  double second;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%n", &year, &month,
                  &day, &hour, &minute, &second, &consumed) != 6) {
    return false;
  }
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 ||
      minute > 59 || !(second >= 0.0 && second < 61.0)) {
    return false;
  }
  const std::string zone = text.substr(consumed);
  int offset_s = 0;
  if (zone != "Z" && !zone.empty()) {
    int zh, zm;
    char sign;
    if (std::sscanf(zone.c_str(), "%c%2d:%2d", &sign, &zh, &zm) != 3 ||
        zone.size() != 6 || (sign != '+' && sign != '-')) {
      return false;
    }
    offset_s = (sign == '+' ? 1 : -1) * (zh * 3600 + zm * 60);
  }
  std::tm tm = {};
  tm.tm_year = year - 1900;
  tm.tm_mon = month - 1;
  tm.tm_mday = day;
  tm.tm_hour = hour;
  tm.tm_min = minute;
  const double whole = std::floor(second);
  tm.tm_sec = static_cast<int>(whole);
  *t = static_cast<double>(timegm(&tm)) + (second - whole) - offset_s;
  return true;
}

bool ParseNumber(const char* text, double* value) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  std::string rest;
  return static_cast<bool>(in >> *value) && !(in >> rest) &&
         std::isfinite(*value);
}

}  // namespace

struct EnuFrame::Impl {
  GeographicLib::LocalCartesian projection;
};

EnuFrame::EnuFrame(const GeoPoint& origin)
    : origin_(origin),
      impl_(std::make_unique<Impl>(Impl{
          GeographicLib::LocalCartesian(origin.lat, origin.lon, origin.alt)})) {
  CheckGeoPoint(origin, "ENU origin");
}

EnuFrame::~EnuFrame() = default;

EnuFrame::EnuFrame(const EnuFrame& other)
    : origin_(other.origin_), impl_(std::make_unique<Impl>(*other.impl_)) {}

EnuFrame& EnuFrame::operator=(const EnuFrame& other) {
  if (this != &other) {
    origin_ = other.origin_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}

Eigen::Vector3d EnuFrame::ToEnu(const GeoPoint& p) const {
  Eigen::Vector3d enu;
  impl_->projection.Forward(p.lat, p.lon, p.alt, enu.x(), enu.y(), enu.z());
  return enu;
}

GeoPoint EnuFrame::ToGeo(const Eigen::Vector3d& enu) const {
  GeoPoint p;
  impl_->projection.Reverse(enu.x(), enu.y(), enu.z(), p.lat, p.lon, p.alt);
  return p;
}

namespace {

// The element's local name: after any namespace prefix.
std::string LocalName(const pugi::xml_node& node) {
  const std::string name = node.name();
  const auto colon = name.rfind(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

// A fix's <hdop> and <extensions> accuracy (`accuracy` or `hacc`, metres),
// each only where present; not a positive number is an error.
void ReadGpxAccuracy(const std::string& file, const std::string& where,
                     const pugi::xml_node& pt, GpxPoint* point) {
  auto read = [&](const pugi::xml_node& node, double* value) {
    if (!ParseNumber(node.child_value(), value) || !(*value > 0.0)) {
      throw FileError(file, where + ": <" + node.name() + "> '" +
                                node.child_value() +
                                "' is not a positive number");
    }
  };
  if (const pugi::xml_node hdop = pt.child("hdop")) read(hdop, &point->hdop);
  const pugi::xml_node accuracy =
      pt.child("extensions").find_node([](const pugi::xml_node& node) {
        const std::string name = LocalName(node);
        return name == "accuracy" || name == "hacc";
      });
  if (accuracy) read(accuracy, &point->accuracy_m);
}

}  // namespace

std::string FormatIsoTime(double t) {
  double whole = std::floor(t);
  long millis = std::lround((t - whole) * 1000.0);
  if (millis == 1000) {
    whole += 1.0;
    millis = 0;
  }
  const std::time_t seconds = static_cast<std::time_t>(whole);
  std::tm tm = {};
  gmtime_r(&seconds, &tm);
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%04d-%02d-%02dT%02d:%02d:%02d.%03ldZ",
                tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                tm.tm_min, tm.tm_sec, millis);
  return buffer;
}

GpxTrack ReadGpx(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = ReadFile(path);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    throw FileError(file, std::string("not valid XML: ") +
                              parsed.description() + " at byte " +
                              std::to_string(parsed.offset));
  }
  const pugi::xml_node gpx = doc.child("gpx");
  if (!gpx) throw FileError(file, "no <gpx> root element");
  const pugi::xml_node trk = gpx.child("trk");
  if (!trk) throw FileError(file, "no <trk> element");
  GpxTrack track;
  track.name = trk.child_value("name");
  int index = 0;
  for (const pugi::xml_node seg : trk.children("trkseg")) {
    for (const pugi::xml_node pt : seg.children("trkpt")) {
      const std::string where = "<trkpt> " + std::to_string(index);
      GpxPoint point;
      const pugi::xml_attribute lat = pt.attribute("lat");
      const pugi::xml_attribute lon = pt.attribute("lon");
      if (!lat || !lon)
        throw FileError(file, where + ": missing lat or lon attribute");
      if (!ParseNumber(lat.value(), &point.position.lat) ||
          !ParseNumber(lon.value(), &point.position.lon)) {
        throw FileError(file, where + ": lat/lon are not numbers");
      }
      try {
        CheckGeoPoint(point.position, where);
      } catch (const ConfigError& e) {
        throw FileError(file, e.what());
      }
      if (const pugi::xml_node ele = pt.child("ele")) {
        if (!ParseNumber(ele.child_value(), &point.position.alt)) {
          throw FileError(file, where + ": <ele> '" + ele.child_value() +
                                    "' is not a number");
        }
      }
      ReadGpxAccuracy(file, where, pt, &point);
      const pugi::xml_node time = pt.child("time");
      if (!time) throw FileError(file, where + ": missing <time>");
      if (!ParseIsoTime(time.child_value(), &point.t)) {
        throw FileError(file, where + ": <time> '" + time.child_value() +
                                  "' is not an ISO 8601 UTC time");
      }
      // Interpolating between fixes needs their times to rise.
      if (!track.points.empty() && !(point.t > track.points.back().t)) {
        throw FileError(file, where + ": <time> '" + time.child_value() +
                                  (point.t == track.points.back().t
                                       ? "' repeats the previous fix's time"
                                       : "' is before the previous fix's"));
      }
      track.points.push_back(point);
      ++index;
    }
  }
  return track;
}

void WriteGpx(const std::filesystem::path& path, const GpxTrack& track) {
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node gpx = doc.append_child("gpx");
  gpx.append_attribute("version") = "1.1";
  gpx.append_attribute("creator") = "vl";
  gpx.append_attribute("xmlns") = "http://www.topografix.com/GPX/1/1";
  pugi::xml_node trk = gpx.append_child("trk");
  if (!track.name.empty()) trk.append_child("name").text() = track.name.c_str();
  pugi::xml_node seg = trk.append_child("trkseg");
  char buffer[64];
  for (const GpxPoint& p : track.points) {
    pugi::xml_node pt = seg.append_child("trkpt");
    std::snprintf(buffer, sizeof(buffer), "%.9f", p.position.lat);
    pt.append_attribute("lat") = buffer;
    std::snprintf(buffer, sizeof(buffer), "%.9f", p.position.lon);
    pt.append_attribute("lon") = buffer;
    std::snprintf(buffer, sizeof(buffer), "%.4f", p.position.alt);
    pt.append_child("ele").text() = buffer;
    pt.append_child("time").text() = FormatIsoTime(p.t).c_str();
    if (std::isfinite(p.hdop)) {
      std::snprintf(buffer, sizeof(buffer), "%.2f", p.hdop);
      pt.append_child("hdop").text() = buffer;
    }
    if (std::isfinite(p.accuracy_m)) {
      std::snprintf(buffer, sizeof(buffer), "%.2f", p.accuracy_m);
      pt.append_child("extensions").append_child("accuracy").text() = buffer;
    }
  }
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  WriteFileAtomic(path, out.str());
}

}  // namespace vl
