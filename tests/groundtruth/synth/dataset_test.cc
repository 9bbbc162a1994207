#include "groundtruth/synth/dataset.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "groundtruth/synth/trajectory.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/tum.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl::synth {
namespace {

namespace fs = std::filesystem;

// What the generator handed to the renderer, per sequence, through the hook.
struct Recorded {
  std::map<std::string, std::vector<Rigid3d>> poses;
  std::map<std::string, std::vector<std::size_t>> frame_hashes;
};

DatasetOptions Tiny(uint64_t seed) {
  DatasetOptions o;
  o.seed = seed;
  o.length_m = 12.0;
  o.width = 160;
  o.height = 90;
  o.fps = 5.0;
  return o;
}

Recorded Generate(const DatasetOptions& o, const fs::path& out) {
  Recorded rec;
  ThreadPool pool(2);
  GenerateDataset(
      o, out, &pool, {},
      [&](const std::string& seq, long index, const Rigid3d& pose,
          const Image& image) {
        EXPECT_EQ(index, static_cast<long>(rec.poses[seq].size()));
        rec.poses[seq].push_back(pose);
        const std::string bytes(reinterpret_cast<const char*>(image.data()),
                                image.size_bytes());
        rec.frame_hashes[seq].push_back(std::hash<std::string>{}(bytes));
      });
  return rec;
}

class DatasetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing_util::TempDir("vl_synth_dataset") / "a");
    recorded_ = new Recorded(Generate(Tiny(7), *dir_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_->parent_path());
    delete dir_;
    delete recorded_;
  }
  static fs::path* dir_;
  static Recorded* recorded_;
};
fs::path* DatasetTest::dir_ = nullptr;
Recorded* DatasetTest::recorded_ = nullptr;

TEST(DatasetOptions, DefaultsAndQuickPresetAreValid) {
  DatasetOptions o;
  EXPECT_NO_THROW(o.Check());
  ApplyQuickPreset(&o);
  EXPECT_NO_THROW(o.Check());
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, 360);
  o.width = 641;
  EXPECT_THROW(o.Check(), ConfigError);
}

TEST_F(DatasetTest, GroundTruthIsExactlyThePosesRendered) {
  const std::map<std::string, std::string> files = {
      {"survey", "survey_gt.txt"},
      {"same-day", "query_same_day_gt.txt"},
      {"different-day", "query_different_day_gt.txt"},
      {"marks", "marks_gt.txt"}};
  for (const auto& [seq, file] : files) {
    const Trajectory gt = ReadTum(*dir_ / file);
    const std::vector<Rigid3d>& rendered = recorded_->poses.at(seq);
    ASSERT_EQ(gt.size(), rendered.size()) << seq;
    ASSERT_GT(gt.size(), 3u) << seq;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      EXPECT_LT(
          (gt[i].world_from_cam.translation - rendered[i].translation).norm(),
          1e-8)
          << seq << " " << i;
      EXPECT_LT(
          RotationAngle(gt[i].world_from_cam.rotation, rendered[i].rotation),
          1e-9)
          << seq << " " << i;
      if (seq != "marks") EXPECT_NEAR(gt[i].t, i / 5.0, 1e-6);
    }
  }
}

TEST_F(DatasetTest, SameSeedGivesIdenticalOutputOtherSeedDoesNot) {
  const fs::path b = testing_util::TempDir("vl_synth_dataset") / "b";
  const Recorded again = Generate(Tiny(7), b);
  for (const char* f :
       {"survey_gt.txt", "query_same_day_gt.txt", "query_different_day_gt.txt",
        "marks_gt.txt", "marks_truth.csv", "marks_times.txt",
        "query_same_day_clicks.csv", "query_different_day_clicks.csv",
        "survey.gpx", "control_points.csv", "landmarks.csv", "path.csv",
        "camera.yaml"}) {
    EXPECT_EQ(ReadFile(*dir_ / f), ReadFile(b / f)) << f;
  }
  EXPECT_EQ(again.frame_hashes, recorded_->frame_hashes);
  fs::remove_all(b);

  const fs::path c = testing_util::TempDir("vl_synth_dataset") / "c";
  DatasetOptions other = Tiny(8);
  const Recorded different = Generate(other, c);
  EXPECT_NE(ReadFile(*dir_ / "survey_gt.txt"), ReadFile(c / "survey_gt.txt"));
  EXPECT_NE(different.frame_hashes, recorded_->frame_hashes);
  fs::remove_all(c);
}

TEST_F(DatasetTest, QueriesRunBesideTheRouteAtAnotherHeightAndPace) {
  const DatasetManifest m = ReadDatasetManifest(*dir_ / "dataset.yaml");
  std::vector<Eigen::Vector3d> route;
  {
    std::ifstream in(*dir_ / "path.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream s(line);
      Eigen::Vector3d p;
      s >> p.x() >> p.y() >> p.z();
      route.push_back(p);
    }
  }
  const std::vector<double> arc = RouteArcLengths(route);
  auto stats = [&](const Trajectory& t) {
    double lo = 1e9, hi = -1e9, z = 0.0;
    for (const StampedPose& p : t) {
      const Eigen::Vector3d c = p.world_from_cam.translation;
      const double d =
          (RoutePoint(route, arc, ProjectOntoRoute(route, arc, c)) - c)
              .head<2>()
              .norm();
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      z += c.z() / t.size();
    }
    return std::array<double, 3>{lo, hi, z};
  };
  const auto survey = stats(ReadTum(m.survey.ground_truth));
  EXPECT_LT(survey[1], 0.05);  // On the route, up to the sway.
  const double speed_survey =
      (arc.back() - 2.0) / ReadTum(m.survey.ground_truth).back().t;
  EXPECT_NEAR(speed_survey, 1.4, 0.15);
  for (int q = 0; q < 2; ++q) {
    const Trajectory gt = ReadTum(m.queries[q].ground_truth);
    const auto s = stats(gt);
    EXPECT_GT(s[0], 0.3 - 0.02) << m.queries[q].name;
    EXPECT_LT(s[1], 1.0 + 0.02) << m.queries[q].name;
    EXPECT_GT(std::abs(s[2] - survey[2]), 0.05) << m.queries[q].name;
    EXPECT_GT(std::abs(gt.back().t - ReadTum(m.survey.ground_truth).back().t),
              0.3)
        << m.queries[q].name;
  }
}

TEST_F(DatasetTest, ClickTruthMarksLandmarkPassesInsideTheVideo) {
  const std::string clicks = ReadFile(*dir_ / "query_same_day_clicks.csv");
  std::istringstream in(clicks);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "index,t");
  const double duration = recorded_->poses.at("same-day").size() / 5.0;
  int rows = 0;
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(line.find(',') + 1));
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, duration);
    ++rows;
  }
  // Street poles are about 20 m apart: a 12 m street passes at most one.
  EXPECT_LE(rows, 4);
}

TEST_F(DatasetTest, ControlPointsGeoreferenceMatchesTheirEnuPositions) {
  const DatasetManifest m = ReadDatasetManifest(*dir_ / "dataset.yaml");
  ASSERT_TRUE(m.geo_origin.has_value());
  const EnuFrame enu(*m.geo_origin);
  std::ifstream in(m.control_points);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "id,x,y,z,lat,lon,alt");
  int n = 0;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    std::string id;
    Eigen::Vector3d p;
    GeoPoint g;
    s >> id >> p.x() >> p.y() >> p.z() >> g.lat >> g.lon >> g.alt;
    EXPECT_LT((enu.ToEnu(g) - p).norm(), 0.01) << id;
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST_F(DatasetTest, ExistingDatasetNeedsForce) {
  ThreadPool pool(1);
  EXPECT_THROW(GenerateDataset(Tiny(7), *dir_, &pool), FileError);
}

}  // namespace
}  // namespace vl::synth
