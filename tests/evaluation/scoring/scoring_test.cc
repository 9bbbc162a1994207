#include "evaluation/scoring/scoring.h"

#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/geometry/trajectory_io.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

// A curved path at 10 Hz with a rotation that turns along it.
Trajectory Path(int n, double y_offset = 0.0) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    StampedPose p;
    p.t = 0.1 * i;
    p.world_from_cam = Rigid3d(
        Eigen::Quaterniond(
            Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitZ())),
        Eigen::Vector3d(i, 0.02 * i * i + y_offset, 0.5 * std::sin(0.3 * i)));
    p.name = "f" + std::to_string(i) + ".jpg";
    t.push_back(p);
  }
  return t;
}

class Scoring : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing_util::TempDir("vl_scoring"); }
  TrajectoryFile Write(const std::string& name, const Trajectory& t,
                       TrajectoryFormat format) {
    const fs::path path = dir_ / name;
    WriteTrajectory(path, t, format);
    return {path, format, {}};
  }
  fs::path dir_;
};

TEST_F(Scoring, EveryFormatGivesTheSameFigures) {
  const Trajectory gt = Path(30), est = Path(30, 0.2);
  ScoringRequest request;
  request.ground_truth = Write("gt.txt", gt, TrajectoryFormat::kTum);
  request.estimates.push_back(Write("est.txt", est, TrajectoryFormat::kTum));
  const ScoringResult tum = ScoreTrajectories(request);
  ASSERT_EQ(tum.estimates.size(), 1u);
  ASSERT_TRUE(tum.estimates[0].evaluation.ok());
  EXPECT_NEAR(tum.estimates[0].evaluation.ape_m.rmse, 0.2, 1e-8);
  for (TrajectoryFormat f :
       {TrajectoryFormat::kKitti, TrajectoryFormat::kColmap,
        TrajectoryFormat::kVisualLocalization}) {
    const std::string ext = TrajectoryFormatName(f) + ".txt";
    request.ground_truth = Write("gt_" + ext, gt, f);
    request.estimates = {Write("est_" + ext, est, f)};
    const ScoringResult r = ScoreTrajectories(request);
    const TrajectoryEvaluation& e = r.estimates[0].evaluation;
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_EQ(e.pairs.size(), 30u);
    EXPECT_NEAR(e.ape_m.rmse, 0.2, 1e-8);
    EXPECT_NEAR(e.rpe.translation_m.rmse,
                tum.estimates[0].evaluation.rpe.translation_m.rmse, 1e-8);
  }
  EXPECT_EQ(ScoreTrajectories(request).estimates[0].key, PoseKey::kName);
}

TEST_F(Scoring, KittiPairsByLineOrByItsTimes) {
  Trajectory gt = Path(20), est = Path(20, 0.1);
  // Without times, the estimate's 15 lines cannot pair with 20.
  Trajectory shorter(est.begin() + 5, est.end());
  ScoringRequest request;
  request.ground_truth = Write("gt.kitti", gt, TrajectoryFormat::kKitti);
  request.estimates = {Write("est.kitti", shorter, TrajectoryFormat::kKitti)};
  EXPECT_THROW(ScoreTrajectories(request), ConfigError);
  // With both times files, by time.
  request.ground_truth.times = KittiTimesPath(request.ground_truth.path);
  request.estimates[0].times = KittiTimesPath(request.estimates[0].path);
  const ScoringResult r = ScoreTrajectories(request);
  EXPECT_EQ(r.estimates[0].key, PoseKey::kTime);
  EXPECT_EQ(r.estimates[0].evaluation.pairs.size(), 15u);
  EXPECT_NEAR(r.estimates[0].evaluation.ape_m.max, 0.1, 1e-8);
  // A timed estimate against an untimed ground truth cannot pair.
  request.ground_truth.times.clear();
  EXPECT_THROW(ScoreTrajectories(request), ConfigError);
}

TEST_F(Scoring, NamesAgainstTimesIsAClearError) {
  ScoringRequest request;
  request.ground_truth = Write("gt.txt", Path(5), TrajectoryFormat::kTum);
  request.estimates = {
      Write("est.txt", Path(5), TrajectoryFormat::kVisualLocalization)};
  try {
    ScoreTrajectories(request);
    ADD_FAILURE() << "paired names with times";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("est.txt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("image name"), std::string::npos);
  }
}

TEST_F(Scoring, AlignmentFromAnotherPairOfFiles) {
  // The estimate's world is the truth's shifted 5 m in x; the shift is fitted
  // on a separate survey pair and applied to the query.
  auto shifted = [](Trajectory t) {
    for (StampedPose& p : t) p.world_from_cam.translation.x() += 5.0;
    return t;
  };
  const Trajectory survey_gt = Path(20), query_gt = Path(10, 1.0);
  Trajectory query_est = shifted(query_gt);
  query_est[3].world_from_cam.translation.z() += 0.3;  // Its one error.
  ScoringRequest request;
  request.ground_truth =
      Write("query_gt.txt", query_gt, TrajectoryFormat::kTum);
  request.estimates = {Write("query.txt", query_est, TrajectoryFormat::kTum)};
  request.options.align = TrajectoryAlignment::kSe3;
  request.align_with = {
      Write("survey_gt.txt", survey_gt, TrajectoryFormat::kTum),
      Write("survey.txt", shifted(survey_gt), TrajectoryFormat::kTum)};
  const TrajectoryEvaluation e =
      ScoreTrajectories(request).estimates[0].evaluation;
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_NEAR(e.ape_m.max, 0.3, 1e-8);
  EXPECT_NEAR(e.pairs[0].position_m, 0.0, 1e-8);
  // Fitted on its own pairs, the query's alignment spreads its error.
  request.align_with.reset();
  EXPECT_LT(ScoreTrajectories(request).estimates[0].evaluation.ape_m.max, 0.29);
}

TEST_F(Scoring, JsonHoldsEachEstimateSideBySide) {
  ScoringRequest request;
  request.ground_truth = Write("gt.txt", Path(30), TrajectoryFormat::kTum);
  request.estimates = {Write("a.txt", Path(30, 0.1), TrajectoryFormat::kTum),
                       Write("b.txt", Path(12, 0.3), TrajectoryFormat::kTum),
                       Write("far.txt", Path(0), TrajectoryFormat::kTum)};
  const ScoringResult r = ScoreTrajectories(request);
  const nlohmann::json j = ScoringJson(r, request.options);
  ASSERT_EQ(j["estimates"].size(), 3u);
  const nlohmann::json& a = j["estimates"][0];
  EXPECT_EQ(a["name"], "a");
  EXPECT_EQ(a["status"], "ok");
  EXPECT_EQ(a["matched"], 30);
  for (const char* key : {"rmse", "mean", "median", "std", "min", "max"}) {
    EXPECT_NEAR(a["ape"][key].get<double>(),
                key == std::string("std") ? 0.0 : 0.1, 1e-8)
        << key;
  }
  EXPECT_TRUE(a["rpe"].contains("rmse"));
  EXPECT_EQ(a["rpe"]["delta_unit"], "f");
  EXPECT_EQ(a["alignment"]["method"], "none");
  EXPECT_DOUBLE_EQ(a["alignment"]["scale"].get<double>(), 1.0);
  EXPECT_EQ(a["recall"]["bins"].size(), 3u);
  EXPECT_EQ(j["estimates"][1]["matched"], 12);
  EXPECT_NEAR(j["estimates"][1]["coverage"].get<double>(), 0.4, 1e-12);
  EXPECT_NE(j["estimates"][2]["status"], "ok");
  EXPECT_FALSE(j["estimates"][2].contains("ape"));
  const std::string table = ScoringTable(r);
  EXPECT_NE(table.find("far"), std::string::npos);
}

}  // namespace
}  // namespace vl
