#include "groundtruth/annotate/align.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/geo/geodesy.h"

namespace vl::annotate {
namespace {

const GeoPoint kOrigin{41.8708, -87.6505, 181.0};

// Control points from model points under a known model -> ENU similarity.
std::vector<ControlPoint> MakePoints(
    const Sim3d& enu_from_model, const std::vector<Eigen::Vector3d>& model) {
  const EnuFrame enu(kOrigin);
  std::vector<ControlPoint> points;
  for (std::size_t i = 0; i < model.size(); ++i) {
    ControlPoint p;
    p.id = "cp" + std::to_string(i);
    p.xyz = model[i];
    p.geo = enu.ToGeo(enu_from_model * model[i]);
    points.push_back(p);
  }
  return points;
}

Sim3d TrueTransform() {
  return Sim3d(2.5,
               Eigen::Quaterniond(Eigen::AngleAxisd(
                   0.7, Eigen::Vector3d(0.1, 0.2, 1).normalized())),
               Eigen::Vector3d(12.0, -30.0, 1.5));
}

const std::vector<Eigen::Vector3d> kModel = {
    {0, 0, 0}, {10, 0, 0.5}, {10, 8, 1}, {0, 8, 3}, {5, 4, -2}};

TEST(AlignOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(AlignOptions{}.Check());
}

TEST(AlignToGeo, ExactPointsGiveTheTransform) {
  const Sim3d truth = TrueTransform();
  const Alignment a = AlignToGeo(MakePoints(truth, kModel), kOrigin, {});
  ASSERT_TRUE(a.ok) << a.error;
  for (double r : a.residuals_m) EXPECT_LT(r, 0.01);
  EXPECT_LT(a.rms_m, 0.01);
  EXPECT_NEAR(a.enu_from_model.scale, truth.scale, 1e-4);
  EXPECT_LT((a.enu_from_model.translation - truth.translation).norm(), 0.01);
  EXPECT_LT(
      a.enu_from_model.rotation.angularDistance(truth.rotation) * 180 / M_PI,
      0.01);
  EXPECT_TRUE(a.warnings.empty());
}

TEST(AlignToGeo, DefaultOriginIsThePointsMean) {
  const Alignment a =
      AlignToGeo(MakePoints(TrueTransform(), kModel), std::nullopt, {});
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.origin.lat, kOrigin.lat, 1e-3);
  EXPECT_LT(a.rms_m, 0.01);
}

TEST(AlignToGeo, RobustToOneBadPointAndNamesIt) {
  const Sim3d truth = TrueTransform();
  auto points = MakePoints(truth, kModel);
  // 1 m off in ENU on point 2.
  const EnuFrame enu(kOrigin);
  points[2].geo =
      enu.ToGeo(enu.ToEnu(points[2].geo) + Eigen::Vector3d(0.6, -0.8, 0.0));
  const Alignment a = AlignToGeo(points, kOrigin, {});
  ASSERT_TRUE(a.ok) << a.error;
  for (std::size_t i = 0; i < kModel.size(); ++i) {
    EXPECT_LT((a.enu_from_model * kModel[i] - truth * kModel[i]).norm(), 0.2)
        << i;
  }
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_NE(a.warnings[0].find("cp2"), std::string::npos) << a.warnings[0];
}

TEST(AlignToGeo, RejectsDegenerateSets) {
  const Sim3d truth = TrueTransform();
  Alignment a =
      AlignToGeo(MakePoints(truth, {{0, 0, 0}, {1, 0, 0}}), kOrigin, {});
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.error.find("at least 3"), std::string::npos) << a.error;
  a = AlignToGeo(
      MakePoints(truth, {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}}), kOrigin,
      {});
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.error.find("duplicate"), std::string::npos) << a.error;
  EXPECT_NE(a.error.find("cp1"), std::string::npos) << a.error;
  a = AlignToGeo(
      MakePoints(truth, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5.0001}}),
      kOrigin, {});
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.error.find("collinear"), std::string::npos) << a.error;
}

TEST(AlignFiles, JsonAndControlPointErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "vl_align_test";
  std::filesystem::create_directories(dir);
  const Alignment a =
      AlignToGeo(MakePoints(TrueTransform(), kModel), kOrigin, {});
  WriteAlignJson(dir / "align.json", a);
  std::ifstream in(dir / "align.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["scale"].get<double>(), 2.5, 1e-4);
  EXPECT_EQ(j["rotation"].size(), 3u);
  EXPECT_EQ(j["residuals_m"].size(), kModel.size());
  EXPECT_NEAR(j["origin"]["lat"].get<double>(), kOrigin.lat, 1e-12);
  EXPECT_TRUE(j.contains("rms_m"));

  std::ofstream(dir / "ok.csv")
      << "id,x,y,z,lat,lon,alt\na,1,2,3,41.0,-87.0,180\n";
  EXPECT_EQ(ReadControlPoints(dir / "ok.csv").size(), 1u);
  std::ofstream(dir / "range.csv") << "id,x,y,z,lat,lon,alt\na,1,2,3,41.0,-87."
                                      "0,180\nb,1,2,3,95.0,-87.0,180\n";
  try {
    ReadControlPoints(dir / "range.csv");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("range.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "cols.csv") << "id,x,y,z\na,1,2,3\n";
  EXPECT_THROW(ReadControlPoints(dir / "cols.csv"), FileError);
  std::ofstream(dir / "empty.csv") << "";
  EXPECT_THROW(ReadControlPoints(dir / "empty.csv"), FileError);
  std::filesystem::remove_all(dir);
}

TEST(ParseGeoPoint, ParsesAndRejects) {
  const GeoPoint p = ParseGeoPoint("41.5,-87.25,180");
  EXPECT_DOUBLE_EQ(p.lon, -87.25);
  EXPECT_THROW(ParseGeoPoint("41.5,-87.25"), UsageError);
  EXPECT_THROW(ParseGeoPoint("41.5,x,1"), UsageError);
  EXPECT_THROW(ParseGeoPoint("91,0,0"), ConfigError);
}

}  // namespace
}  // namespace vl::annotate
