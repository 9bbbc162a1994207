#include "localizer/mapping/priors.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

// A TUM priors file: lines with a last sigma column carry it, the others
// none; lines are sorted by time with their sigmas.
TEST(PriorsTest, TumLinesMayCarryTheirSigma) {
  const fs::path dir = testing_util::TempDir("vl_priors");
  std::ofstream(dir / "p.txt") << "# t x y z [qx qy qz qw] [sigma_m]\n"
                                  "1.0 1 0 0 0 0 0 1 0.02\n"
                                  "0.0 0 0 0\n"
                                  "2.0 2 0 0 0.5\n"
                                  "3.0 3 0 0 0 0 0 1\n";
  const PriorTrack track = ReadTumPriors(dir / "p.txt");
  EXPECT_EQ(track.source, "tum");
  ASSERT_EQ(track.positions.size(), 4u);
  ASSERT_EQ(track.sigma_m.size(), 4u);
  EXPECT_DOUBLE_EQ(track.positions[0].t, 0.0);
  EXPECT_DOUBLE_EQ(track.sigma_m[0], 0.0);
  EXPECT_DOUBLE_EQ(track.sigma_m[1], 0.02);
  EXPECT_DOUBLE_EQ(track.positions[2].world_from_cam.translation.x(), 2.0);
  EXPECT_DOUBLE_EQ(track.sigma_m[2], 0.5);
  EXPECT_DOUBLE_EQ(track.sigma_m[3], 0.0);
  EXPECT_EQ(track.OwnSigmas(), 2);
  // The nearest line's own sigma, else the fallback.
  EXPECT_DOUBLE_EQ(PriorSigmaAt(track, 1.1, 9.0), 0.02);
  EXPECT_DOUBLE_EQ(PriorSigmaAt(track, 1.9, 9.0), 0.5);
  EXPECT_DOUBLE_EQ(PriorSigmaAt(track, 0.2, 9.0), 9.0);
  EXPECT_DOUBLE_EQ(PriorSigmaAt(track, 7.0, 9.0), 9.0);
  const PriorOptions options;
  EXPECT_DOUBLE_EQ(DefaultPriorSigma(track, options), options.survey_sigma_m);
}

TEST(PriorsTest, BadSigmaNamesTheFileAndLine) {
  const fs::path dir = testing_util::TempDir("vl_priors");
  for (const std::string bad :
       {"0.0 0 0 0 -1", "0.0 0 0 0 0 0 0 1 x", "0.0 0 0 0 0 0 0 1 0.1 2"}) {
    std::ofstream(dir / "bad.txt") << "0.5 0 0 0\n" << bad << "\n";
    try {
      ReadTumPriors(dir / "bad.txt");
      ADD_FAILURE() << "read: " << bad;
    } catch (const FileError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.txt"), std::string::npos) << what;
      EXPECT_NE(what.find("line 2"), std::string::npos) << what;
    }
  }
}

// A GPX fix's sigma is its reported accuracy, else its hdop times the user
// range error, else none (the GPS default then applies).
TEST(PriorsTest, GpxFixesCarryTheirReportedAccuracy) {
  GpxTrack gpx;
  const GeoPoint origin{41.87, -87.65, 181.0};
  for (int i = 0; i < 3; ++i) {
    GpxPoint p;
    p.position = origin;
    p.position.lat += 1e-5 * i;
    p.t = 1000.0 + i;
    gpx.points.push_back(p);
  }
  gpx.points[0].accuracy_m = 3.0;
  gpx.points[0].hdop = 2.0;  // The accuracy wins.
  gpx.points[1].hdop = 0.8;
  PriorOptions options;
  options.gps_uere_m = 4.0;
  const PriorTrack track = GpxPriors(gpx, origin, 0.5, options);
  EXPECT_EQ(track.source, "gpx");
  ASSERT_EQ(track.positions.size(), 3u);
  EXPECT_DOUBLE_EQ(track.positions[0].t, -0.5);
  EXPECT_NEAR(track.positions[2].world_from_cam.translation.y(), 2.2, 0.05);
  EXPECT_DOUBLE_EQ(track.sigma_m[0], 3.0);
  EXPECT_DOUBLE_EQ(track.sigma_m[1], 3.2);
  EXPECT_DOUBLE_EQ(track.sigma_m[2], 0.0);
  EXPECT_DOUBLE_EQ(DefaultPriorSigma(track, options), options.gps_sigma_m);
  EXPECT_DOUBLE_EQ(PriorSigmaAt(track, 1.6, 5.0), 5.0);
  options.gps_uere_m = 0.0;
  EXPECT_THROW(options.Check(), ConfigError);
}

}  // namespace
}  // namespace vl
