#include "groundtruth/annotate/export.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "localizer/base/error.h"
#include "localizer/geo/geodesy.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl::annotate {
namespace {
namespace fs = std::filesystem;

const GeoPoint kOrigin{41.8708, -87.6505, 181.0};

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_util::TempDir("vl_export_test");
    fs::create_directories(dir_);
    for (int i = 0; i < 5; ++i) {
      StampedPose p;
      p.t = 0.5 * i;
      p.world_from_cam.translation = Eigen::Vector3d(10.0 * i, 5.0 * i, 1.5);
      trajectory_.push_back(p);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  Trajectory trajectory_;
};

TEST(ExportOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(ExportOptions{}.Check());
}

TEST_F(ExportTest, AllFormatsParseBack) {
  const EnuFrame enu(kOrigin);
  const GeoPoint last =
      enu.ToGeo(trajectory_.back().world_from_cam.translation);
  ExportOptions options;
  options.epoch_s = 1718452800.0;

  ExportTrack(trajectory_, kOrigin, dir_ / "t.gpx", TrackFormat::kGpx, options);
  const GpxTrack gpx = ReadGpx(dir_ / "t.gpx");
  ASSERT_EQ(gpx.points.size(), 5u);
  EXPECT_NEAR(gpx.points.back().position.lat, last.lat, 1e-7);
  EXPECT_NEAR(gpx.points.back().position.lon, last.lon, 1e-7);
  EXPECT_NEAR(gpx.points.back().t, 1718452802.0, 1e-2);

  ExportTrack(trajectory_, kOrigin, dir_ / "t.geojson", TrackFormat::kGeoJson,
              options);
  std::ifstream in(dir_ / "t.geojson");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& coords = j["features"][0]["geometry"]["coordinates"];
  EXPECT_EQ(j["features"][0]["geometry"]["type"], "LineString");
  ASSERT_EQ(coords.size(), 5u);
  EXPECT_NEAR(coords[4][0].get<double>(), last.lon, 1e-9);
  EXPECT_NEAR(coords[4][1].get<double>(), last.lat, 1e-9);
  EXPECT_NEAR(coords[4][2].get<double>(), last.alt, 1e-6);

  ExportTrack(trajectory_, kOrigin, dir_ / "t.kml", TrackFormat::kKml, options);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file((dir_ / "t.kml").c_str()));
  const std::string text =
      doc.select_node("/kml/Document/Placemark/LineString/coordinates")
          .node()
          .text()
          .get();
  std::istringstream points(text);
  std::string point, final_point;
  int count = 0;
  while (points >> point) {
    ++count;
    final_point = point;
  }
  EXPECT_EQ(count, 5);
  double lon = 0, lat = 0, alt = 0;
  ASSERT_EQ(std::sscanf(final_point.c_str(), "%lf,%lf,%lf", &lon, &lat, &alt),
            3);
  EXPECT_NEAR(lat, last.lat, 1e-7);
  EXPECT_NEAR(lon, last.lon, 1e-7);
}

TEST_F(ExportTest, RejectsEmptyTrajectoriesAndBadOrigins) {
  EXPECT_THROW(ExportTrack({}, kOrigin, dir_ / "e.gpx", TrackFormat::kGpx),
               ConfigError);
  EXPECT_THROW(ExportTrack(trajectory_, GeoPoint{100, 0, 0}, dir_ / "e.gpx",
                           TrackFormat::kGpx),
               ConfigError);
  EXPECT_FALSE(fs::exists(dir_ / "e.gpx"));
}

}  // namespace
}  // namespace vl::annotate
