#include "localizer/mapping/alignment.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

const Sim3d kWorldFromModel(3.0,
                            Eigen::Quaterniond(Eigen::AngleAxisd(
                                0.7, Eigen::Vector3d(1, 2, 3).normalized())),
                            Eigen::Vector3d(10, -4, 2));

// Model-frame centres on a curve (not collinear), and their world positions
// sampled at 10 Hz as a TUM ground truth.
void MakeSurvey(std::vector<TimedCentre>* centres, Trajectory* gt) {
  for (int i = 0; i < 40; ++i) {
    const double t = 0.1 * i;
    const Eigen::Vector3d c(i * 0.5, std::sin(i * 0.2) * 2.0, 0.1 * i);
    if (i % 2 == 0) centres->push_back(TimedCentre{i, t, c});
    StampedPose pose;
    pose.t = t;
    pose.world_from_cam.translation = kWorldFromModel * c;
    gt->push_back(pose);
  }
}

TEST(AlignmentTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(AlignmentOptions{}.Check());
}

TEST(AlignmentTest, ParsesSpecs) {
  EXPECT_EQ(AlignSpec::Parse("survey-gt").method, AlignSpec::Method::kSurveyGt);
  EXPECT_EQ(AlignSpec::Parse("none").Name(), "none");
  const AlignSpec c = AlignSpec::Parse("control:a/b.csv");
  EXPECT_EQ(c.method, AlignSpec::Method::kControl);
  EXPECT_EQ(c.file, "a/b.csv");
  EXPECT_EQ(AlignSpec::Parse("gps:x.gpx").Name(), "gps");
  EXPECT_THROW(AlignSpec::Parse("gps:"), UsageError);
  EXPECT_THROW(AlignSpec::Parse("survey"), UsageError);
}

TEST(AlignmentTest, PositionAtInterpolates) {
  Trajectory gt(2);
  gt[0].t = 1.0;
  gt[1].t = 1.1;
  gt[1].world_from_cam.translation = Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(PositionAt(gt, 1.025, 0.2)->x(), 0.25, 1e-12);
  EXPECT_NEAR(PositionAt(gt, 1.15, 0.2)->x(), 1.0, 1e-12);
  EXPECT_FALSE(PositionAt(gt, 2.0, 0.2).has_value());
  EXPECT_FALSE(PositionAt({}, 1.0, 0.2).has_value());
}

TEST(AlignmentTest, SurveyGtRecoversSim3) {
  std::vector<TimedCentre> centres;
  Trajectory gt;
  MakeSurvey(&centres, &gt);
  const AlignmentResult r =
      AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.points_used, 20);
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 1e-6);
  EXPECT_LT(r.rms_m, 1e-6);
  EXPECT_TRUE(
      r.world_from_model.rotation.isApprox(kWorldFromModel.rotation, 1e-6));
}

TEST(AlignmentTest, TooFewOrCollinearIsAStatus) {
  std::vector<TimedCentre> centres;
  Trajectory gt;
  MakeSurvey(&centres, &gt);
  centres.resize(2);
  AlignmentResult r =
      AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("2 usable"), std::string::npos) << r.message;
  std::vector<TimedCentre> line;
  for (int i = 0; i < 10; ++i)
    line.push_back(TimedCentre{i, 0.1 * i, Eigen::Vector3d(i, 0, 0)});
  r = AlignCentres(line, gt, Sim3Options{}, 0.2, "survey-gt");
  EXPECT_FALSE(r.ok);
  // Frames far from any reference time are not used.
  for (TimedCentre& c : centres) c.t += 100.0;
  r = AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.points_used, 0);
}

TEST(AlignmentTest, ControlPointsToEnu) {
  const GeoPoint origin{41.8708, -87.6505, 181.0};
  const EnuFrame enu(origin);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vl_align_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string csv = "id,x,y,z,lat,lon,alt\n";
  const std::vector<Eigen::Vector3d> model = {
      {0, 0, 0}, {10, 0, 0}, {0, 8, 0}, {3, 4, 5}};
  for (std::size_t i = 0; i < model.size(); ++i) {
    const GeoPoint g = enu.ToGeo(kWorldFromModel * model[i]);
    char line[256];
    std::snprintf(line, sizeof(line), "c%zu,%.6f,%.6f,%.6f,%.10f,%.10f,%.4f\n",
                  i, model[i].x(), model[i].y(), model[i].z(), g.lat, g.lon,
                  g.alt);
    csv += line;
  }
  WriteFileAtomic(dir / "cp.csv", csv);
  const std::vector<ControlPoint> points = ReadControlPoints(dir / "cp.csv");
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[3].id, "c3");
  const AlignmentResult r = AlignControlPoints(points, origin, Sim3Options{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.rms_m, 0.01);
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 1e-3);

  WriteFileAtomic(dir / "bad.csv", "id,x,y,z,lat,lon,alt\nc0,1,2,3,91,0,0\n");
  EXPECT_THROW(ReadControlPoints(dir / "bad.csv"), FileError);
  WriteFileAtomic(dir / "bad.csv", "id,x,y\n");
  EXPECT_THROW(ReadControlPoints(dir / "bad.csv"), FileError);
  WriteFileAtomic(dir / "bad.csv", "id,x,y,z,lat,lon,alt\nc0,1,zz,3,41,0,0\n");
  EXPECT_THROW(ReadControlPoints(dir / "bad.csv"), FileError);
  std::filesystem::remove_all(dir);
}

TEST(AlignmentTest, GpsFitIsRobustToNoise) {
  const GeoPoint origin{41.8708, -87.6505, 181.0};
  const EnuFrame enu(origin);
  std::vector<TimedCentre> centres;
  Trajectory gt;
  MakeSurvey(&centres, &gt);
  GpxTrack track;
  const double epoch = 1.7e9;
  for (std::size_t i = 0; i < gt.size(); i += 5) {  // 2 Hz fixes.
    Eigen::Vector3d p = gt[i].world_from_cam.translation;
    p.x() += (i % 3 == 0 ? 0.5 : -0.5);  // Metre-level GPS noise.
    if (i == 20) p.y() += 30.0;          // One outlier.
    track.points.push_back(GpxPoint{enu.ToGeo(p), epoch + gt[i].t});
  }
  const Trajectory gps = GpsTrajectory(track, origin);
  ASSERT_EQ(gps.size(), 8u);
  EXPECT_NEAR(gps[0].t, 0.0, 1e-9);
  Sim3Options sim3;
  sim3.huber_m = 3.0;
  const AlignmentResult r = AlignCentres(centres, gps, sim3, 0.6, "gps");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 0.15);
  EXPECT_GT(r.rms_m, 0.1);
}

}  // namespace
}  // namespace vl
