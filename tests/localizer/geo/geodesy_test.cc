#include "localizer/geo/geodesy.h"
#include "localizer/geo/lat_lon_argument.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

TEST(EnuFrame, MatchesPublishedCartConvertExample) {
  // GeographicLib's CartConvert(1) manual, EXAMPLES section
  // (https://geographiclib.sourceforge.io/C++/doc/CartConvert.1.html):
  // `echo 33.3 44.4 6000 | CartConvert -l 33 44 20` => 37288.97 33374.29
  // 5783.64
  // The manual prints centimetres; our z is 6.6 mm above the printed value, so
  // the tolerance is 1 cm.
  const EnuFrame frame(GeoPoint{33.0, 44.0, 20.0});
  const Eigen::Vector3d enu = frame.ToEnu(GeoPoint{33.3, 44.4, 6000.0});
  EXPECT_NEAR(enu.x(), 37288.97, 0.01);
  EXPECT_NEAR(enu.y(), 33374.29, 0.01);
  EXPECT_NEAR(enu.z(), 5783.64, 0.01);
}

TEST(EnuFrame, RoundTripAndAxes) {
  const EnuFrame frame(GeoPoint{41.8708, -87.6505, 181.0});
  EXPECT_LT(frame.ToEnu(frame.origin()).norm(), 1e-6);
  // North of the origin is +y, east is +x, up is +z.
  EXPECT_GT(frame.ToEnu(GeoPoint{41.8718, -87.6505, 181.0}).y(), 100.0);
  EXPECT_GT(frame.ToEnu(GeoPoint{41.8708, -87.6495, 181.0}).x(), 80.0);
  EXPECT_NEAR(frame.ToEnu(GeoPoint{41.8708, -87.6505, 191.0}).z(), 10.0, 1e-6);
  for (const Eigen::Vector3d enu : {Eigen::Vector3d(12.5, -300.25, 4.0),
                                    Eigen::Vector3d(-5000, 2000, -30)}) {
    const GeoPoint geo = frame.ToGeo(enu);
    EXPECT_LT((frame.ToEnu(geo) - enu).norm(), 1e-6);
  }
  // Copies convert the same way.
  EnuFrame copy = frame;
  copy = EnuFrame(GeoPoint{0, 0, 0});
  copy = frame;
  EXPECT_LT((copy.ToEnu(GeoPoint{41.9, -87.6, 200}) -
             frame.ToEnu(GeoPoint{41.9, -87.6, 200}))
                .norm(),
            1e-9);
}

TEST(Geo, CheckGeoPoint) {
  EXPECT_NO_THROW(CheckGeoPoint(GeoPoint{-90, 180, -10}, "p"));
  EXPECT_THROW(CheckGeoPoint(GeoPoint{90.5, 0, 0}, "p"), ConfigError);
  EXPECT_THROW(CheckGeoPoint(GeoPoint{0, -181, 0}, "p"), ConfigError);
  try {
    CheckGeoPoint(GeoPoint{0, std::nan(""), 0}, "geo_origin");
    ADD_FAILURE() << "NaN accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("geo_origin"), std::string::npos);
  }
  EXPECT_THROW(EnuFrame(GeoPoint{100, 0, 0}), ConfigError);
}

TEST(Gpx, RoundTrip) {
  const fs::path dir = testing_util::TempDir("vl_gpx");
  GpxTrack track;
  track.name = "survey";
  for (int i = 0; i < 4; ++i) {
    track.points.push_back(
        GpxPoint{GeoPoint{41.87 + 1e-5 * i, -87.65 - 2e-5 * i, 181.5 + i},
                 1714566896.25 + i});
  }
  WriteGpx(dir / "track.gpx", track);
  const GpxTrack back = ReadGpx(dir / "track.gpx");
  EXPECT_EQ(back.name, "survey");
  ASSERT_EQ(back.points.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(back.points[i].position.lat, track.points[i].position.lat,
                1e-9);
    EXPECT_NEAR(back.points[i].position.lon, track.points[i].position.lon,
                1e-9);
    EXPECT_NEAR(back.points[i].position.alt, track.points[i].position.alt,
                1e-4);
    EXPECT_NEAR(back.points[i].t, track.points[i].t, 1e-3);
  }
  EXPECT_NE(ReadFile(dir / "track.gpx").find("2024-05-01T12:34:56.250Z"),
            std::string::npos);
}

TEST(Gpx, ReadsOtherWritersTimesAndSegments) {
  const fs::path dir = testing_util::TempDir("vl_gpx");
  std::ofstream(dir / "a.gpx") << R"(<?xml version="1.0"?>
<gpx version="1.1" creator="phone" xmlns="http://www.topografix.com/GPX/1/1">
 <trk><name>walk</name>
  <trkseg><trkpt lat="1.5" lon="2.5"><ele>10</ele><time>1970-01-01T00:00:10Z</time></trkpt></trkseg>
  <trkseg><trkpt lat="1.6" lon="2.6"><time>1970-01-01T01:00:10.5+01:00</time></trkpt></trkseg>
 </trk>
</gpx>)";
  const GpxTrack track = ReadGpx(dir / "a.gpx");
  ASSERT_EQ(track.points.size(), 2u);
  EXPECT_DOUBLE_EQ(track.points[0].t, 10.0);
  EXPECT_DOUBLE_EQ(track.points[0].position.alt, 10.0);
  EXPECT_DOUBLE_EQ(track.points[1].t, 10.5);
  EXPECT_DOUBLE_EQ(track.points[1].position.alt, 0.0);
}

// A fix's accuracy where the writer reports it: <hdop>, and an accuracy in
// metres among its extensions, whatever the namespace.
TEST(Gpx, ReadsReportedAccuracy) {
  const fs::path dir = testing_util::TempDir("vl_gpx");
  std::ofstream(dir / "a.gpx") << R"(<?xml version="1.0"?>
<gpx version="1.1" creator="phone" xmlns="http://www.topografix.com/GPX/1/1"
     xmlns:x="urn:x">
 <trk><trkseg>
  <trkpt lat="1.5" lon="2.5"><time>1970-01-01T00:00:10Z</time><hdop>1.2</hdop></trkpt>
  <trkpt lat="1.5" lon="2.5"><time>1970-01-01T00:00:11Z</time>
   <extensions><x:fix><x:accuracy>3.5</x:accuracy></x:fix></extensions></trkpt>
  <trkpt lat="1.5" lon="2.5"><time>1970-01-01T00:00:12Z</time></trkpt>
 </trkseg></trk>
</gpx>)";
  const GpxTrack track = ReadGpx(dir / "a.gpx");
  ASSERT_EQ(track.points.size(), 3u);
  EXPECT_DOUBLE_EQ(track.points[0].hdop, 1.2);
  EXPECT_TRUE(std::isnan(track.points[0].accuracy_m));
  EXPECT_TRUE(std::isnan(track.points[1].hdop));
  EXPECT_DOUBLE_EQ(track.points[1].accuracy_m, 3.5);
  EXPECT_TRUE(std::isnan(track.points[2].hdop));
  EXPECT_TRUE(std::isnan(track.points[2].accuracy_m));
  std::ofstream(dir / "bad.gpx")
      << "<gpx><trk><trkseg><trkpt lat=\"1\" lon=\"1\"><hdop>-1</hdop>"
         "<time>2020-01-01T00:00:00Z</time></trkpt></trkseg></trk></gpx>";
  try {
    ReadGpx(dir / "bad.gpx");
    ADD_FAILURE() << "a negative hdop was read";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("<hdop>"), std::string::npos)
        << e.what();
  }
}

TEST(Gpx, MalformedFilesNameFileAndElement) {
  const fs::path dir = testing_util::TempDir("vl_gpx");
  auto error_of = [&](const std::string& text) {
    std::ofstream(dir / "bad.gpx") << text;
    try {
      ReadGpx(dir / "bad.gpx");
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string head = "<gpx version=\"1.1\"><trk><trkseg>";
  const std::string tail = "</trkseg></trk></gpx>";
  std::string e = error_of("<gpx><trk>");
  EXPECT_NE(e.find("bad.gpx"), std::string::npos) << e;
  EXPECT_NE(e.find("XML"), std::string::npos) << e;
  e = error_of("<kml/>");
  EXPECT_NE(e.find("<gpx>"), std::string::npos) << e;
  e = error_of("<gpx/>");
  EXPECT_NE(e.find("<trk>"), std::string::npos) << e;
  e = error_of(head +
               "<trkpt lon=\"1\"><time>2020-01-01T00:00:00Z</time></trkpt>" +
               tail);
  EXPECT_NE(e.find("<trkpt> 0"), std::string::npos) << e;
  e = error_of(
      head +
      "<trkpt lat=\"1\" lon=\"1\"><time>2020-01-01T00:00:00Z</time></trkpt>" +
      "<trkpt lat=\"1\" lon=\"1\"><time>yesterday</time></trkpt>" + tail);
  EXPECT_NE(e.find("<trkpt> 1"), std::string::npos) << e;
  EXPECT_NE(e.find("yesterday"), std::string::npos) << e;
  const std::string fix_at_10 =
      "<trkpt lat=\"1\" lon=\"1\"><time>2020-01-01T00:00:10Z</time></trkpt>";
  e = error_of(head + fix_at_10 +
               "<trkpt lat=\"1\" lon=\"1\"><time>2020-01-01T00:00:09Z</time>"
               "</trkpt>" +
               tail);
  EXPECT_NE(e.find("<trkpt> 1: <time> '2020-01-01T00:00:09Z' is before the "
                   "previous fix's"),
            std::string::npos)
      << e;
  e = error_of(head + fix_at_10 + fix_at_10 + tail);
  EXPECT_NE(e.find("<trkpt> 1: <time> '2020-01-01T00:00:10Z' repeats the "
                   "previous fix's time"),
            std::string::npos)
      << e;
  e = error_of(
      head +
      "<trkpt lat=\"95\" lon=\"1\"><time>2020-01-01T00:00:00Z</time></trkpt>" +
      tail);
  EXPECT_NE(e.find("latitude"), std::string::npos) << e;
  e = error_of(
      head +
      "<trkpt lat=\"1\" "
      "lon=\"1\"><ele>high</ele><time>2020-01-01T00:00:00Z</time></trkpt>" +
      tail);
  EXPECT_NE(e.find("<ele>"), std::string::npos) << e;
  e = error_of(head + "<trkpt lat=\"1\" lon=\"1\"></trkpt>" + tail);
  EXPECT_NE(e.find("<time>"), std::string::npos) << e;
}

}  // namespace
TEST(ParseLatLon, ParsesTwoOrThreeNumbers) {
  const LatLonArgument two = ParseLatLon("41.5,-87.25", "--near", false);
  EXPECT_DOUBLE_EQ(two.point.lat, 41.5);
  EXPECT_DOUBLE_EQ(two.point.lon, -87.25);
  EXPECT_FALSE(two.third.has_value());
  const LatLonArgument three = ParseLatLon(" 41.5 , -87.25,30", "--near", true);
  ASSERT_TRUE(three.third.has_value());
  EXPECT_DOUBLE_EQ(*three.third, 30.0);
  for (const char* bad : {"41.5", "41.5,", "41.5,x", "1,2,3,4", "", "1;2"})
    EXPECT_THROW(ParseLatLon(bad, "--near", true), UsageError) << bad;
  EXPECT_THROW(ParseLatLon("1,2,3", "--near", false), UsageError);
  EXPECT_THROW(ParseLatLon("91,2", "--near", false), ConfigError);
  try {
    ParseLatLon("oops", "--near", false);
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--near"), std::string::npos);
  }
}

}  // namespace vl
