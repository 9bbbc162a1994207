#include "localizer/mapping/build_pipeline.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

TEST(BuildPipelineTest, DefaultOptionsAreValidOnceADatasetIsGiven) {
  BuildOptions options;
  EXPECT_THROW(options.Check(), ConfigError);
  options.dataset = "dataset.yaml";
  EXPECT_NO_THROW(options.Check());
  options.align = "sideways";
  EXPECT_THROW(options.Check(), UsageError);
}

TEST(BuildPipelineTest, MapperRetriesAreCheckedLikeTheMapper) {
  BuildOptions options;
  options.dataset = "dataset.yaml";
  options.mapper_retries.push_back({1.5, 2.0});  // Forward motion > 1.
  EXPECT_THROW(options.Check(), ConfigError);
  options.mapper_retries = {{1.0, 0.0}};  // No angle.
  EXPECT_THROW(options.Check(), ConfigError);
  options.mapper_retries = {};
  options.min_registered_fraction = 1.2;
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(BuildPipelineTest, ParsesMapperInitialPairs) {
  BuildOptions options;
  SetMapperInitialPairs("1.0:2", &options);
  EXPECT_DOUBLE_EQ(options.mapper.init_max_forward_motion, 1.0);
  EXPECT_DOUBLE_EQ(options.mapper.init_min_tri_angle, 2.0);
  EXPECT_TRUE(options.mapper_retries.empty());
  SetMapperInitialPairs("0.95:16, 0.9:8 ,1:2.5", &options);
  EXPECT_DOUBLE_EQ(options.mapper.init_min_tri_angle, 16.0);
  ASSERT_EQ(options.mapper_retries.size(), 2u);
  EXPECT_DOUBLE_EQ(options.mapper_retries[0].max_forward_motion, 0.9);
  EXPECT_DOUBLE_EQ(options.mapper_retries[1].min_tri_angle_deg, 2.5);
  EXPECT_EQ(MapperInitialPairsText(options), "0.95:16,0.9:8,1:2.5");
  EXPECT_EQ(MapperInitialPairsText(BuildOptions{}), "0.95:16,0.95:8,1:2");
  for (const char* bad : {"", "0.95", "0.95:", ":16", "0.95:16,", "a:b",
                          "0.95:16:2", "0.95;16"}) {
    EXPECT_THROW(SetMapperInitialPairs(bad, &options), UsageError) << bad;
  }
}

TEST(BuildPipelineTest, ReadsLocations) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vl_build_pipeline_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  WriteFileAtomic(dir / "l.csv",
                  "id,name,x,y,z\n1,door,1.5,2,-3\n# comment\n2,gate,0,0,0\n");
  const std::vector<NamedLocation> l = ReadLocations(dir / "l.csv");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].name, "door");
  EXPECT_EQ(l[0].position, Eigen::Vector3d(1.5, 2, -3));
  EXPECT_EQ(l[1].id, 2);
  WriteFileAtomic(dir / "l.csv", "id,name,x,y,z\n1,door,1.5,two,-3\n");
  EXPECT_THROW(ReadLocations(dir / "l.csv"), FileError);
  WriteFileAtomic(dir / "l.csv", "name,x,y,z\n");
  EXPECT_THROW(ReadLocations(dir / "l.csv"), FileError);
  EXPECT_THROW(ReadLocations(dir / "missing.csv"), FileError);
  std::filesystem::remove_all(dir);
}

TEST(BuildPipelineTest, CameraCentresUseFrameTimes) {
  Reconstruction rec;
  rec.images[4].frame_index = 4;
  rec.images[4].cam_from_world =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 2, 3));
  rec.images[9].frame_index = 9;  // No time: left out.
  const std::vector<TimedCentre> c = CameraCentres(rec, {{4, 0.4}});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].centre, Eigen::Vector3d(-1, -2, -3));
  EXPECT_DOUBLE_EQ(c[0].t, 0.4);
}

TEST(BuildPipelineTest, ReportHasSpecFields) {
  BuildResult r;
  r.selected_frames = {0, 10, 20, 30};
  r.registered_frames = 3;
  r.model.points.resize(2);
  r.model.observations = {3, 4};
  r.alignment.method = "survey-gt";
  r.alignment.rms_m = 0.25;
  r.alignment.residuals_m = {0.1, 0.2, 0.4};
  r.stages_s = {{"select", 1.0}, {"mapper", 2.0}};
  r.compression.table.all_all = {"all/all", 10, 40, 10 * 28 + 40 * 132};
  r.compression.table.min_mean = {">=1/mean", 2, 2, 2 * 160};
  BuildOptions options;
  options.dataset = "d.yaml";
  const nlohmann::json j =
      nlohmann::json::parse(BuildReportJson(r, options, 1234));
  EXPECT_EQ(j["selected_frames"], 4);
  EXPECT_EQ(j["registered_frames"], 3);
  EXPECT_DOUBLE_EQ(j["registered_ratio"].get<double>(), 0.75);
  EXPECT_EQ(j["points"], 2);
  EXPECT_EQ(j["descriptors"], 0);
  EXPECT_EQ(j["model_bytes"], 1234);
  EXPECT_EQ(j["alignment"]["method"], "survey-gt");
  EXPECT_DOUBLE_EQ(j["alignment"]["rms_m"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["alignment"]["median_m"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["stages_s"]["mapper"].get<double>(), 2.0);
  EXPECT_NEAR(j["storage"]["compression_ratio"].get<double>(), 5560.0 / 320.0,
              1e-9);
  EXPECT_EQ(j["priors"]["used"], false);
}

TEST(BuildPipelineTest, ReportListsEveryMapperRun) {
  BuildResult r;
  r.selected_frames = {0, 10};
  BuildResult::MapperAttempt bent;
  bent.setting = {0.95, 16.0};
  bent.registered_frames = 2;
  bent.consistency.pairs = 10;
  bent.consistency.disagreeing_pairs = 4;
  bent.seconds = 3.0;
  BuildResult::MapperAttempt sound = bent;
  sound.setting = {1.0, 2.0};
  sound.consistency.disagreeing_pairs = 0;
  sound.consistency.consistent = true;
  sound.kept = true;
  r.mapper_attempts = {bent, sound};
  BuildOptions options;
  options.dataset = "d.yaml";
  const nlohmann::json j =
      nlohmann::json::parse(BuildReportJson(r, options, 1));
  ASSERT_EQ(j["mapper_attempts"].size(), 2u);
  EXPECT_EQ(j["mapper_attempts"][0]["kept"], false);
  EXPECT_EQ(
      j["mapper_attempts"][0]["two_view_consistency"]["disagreeing_pairs"], 4);
  EXPECT_DOUBLE_EQ(
      j["mapper_attempts"][1]["init_min_tri_angle_deg"].get<double>(), 2.0);
  EXPECT_EQ(j["mapper_attempts"][1]["kept"], true);
  EXPECT_EQ(j["two_view_consistency"]["consistent"], true);
  const std::string summary = MapperAttemptsSummary(r);
  EXPECT_NE(summary.find("init_min_tri_angle 16.0): 2 frames, 4/10 pairs "
                         "disagree"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("2.0): 2 frames, 0/10 pairs disagree"),
            std::string::npos)
      << summary;
  EXPECT_EQ(summary.find("[kept]"), summary.rfind("[kept]"));
}

}  // namespace
}  // namespace vl
