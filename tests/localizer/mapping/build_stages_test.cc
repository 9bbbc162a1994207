#include "localizer/mapping/build_stages.h"

#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/geo/geodesy.h"
#include "tests/localizer/sfm/synthetic_scene.h"

namespace vl {
namespace {

BuildResult::MapperAttempt Attempt(bool consistent, int frames, int pairs,
                                   int disagreeing) {
  BuildResult::MapperAttempt a;
  a.registered_frames = frames;
  a.consistency.consistent = consistent;
  a.consistency.pairs = pairs;
  a.consistency.disagreeing_pairs = disagreeing;
  return a;
}

TEST(BuildStagesTest, MapperSettingsAreTheMappersThenTheRetries) {
  BuildOptions options;
  SetMapperInitialPairs("0.9:16,1:2", &options);
  const std::vector<InitialPairSetting> settings = MapperSettingsToTry(options);
  ASSERT_EQ(settings.size(), 2u);
  EXPECT_DOUBLE_EQ(settings[0].max_forward_motion, 0.9);
  EXPECT_DOUBLE_EQ(settings[0].min_tri_angle_deg, 16.0);
  EXPECT_DOUBLE_EQ(settings[1].max_forward_motion, 1.0);
  EXPECT_DOUBLE_EQ(settings[1].min_tri_angle_deg, 2.0);
  // A forced initial pair is tried once, with the mapper's own settings.
  options.mapper.init_image_id1 = 3;
  options.mapper.init_image_id2 = 4;
  EXPECT_EQ(MapperSettingsToTry(options).size(), 1u);
}

TEST(BuildStagesTest, KeptMapperRunIsConsistentThenLargestThenLeastBent) {
  // Consistency first, however many frames the others have.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(false, 100, 10, 5), Attempt(true, 50, 10, 1)}),
      1u);
  // Then frames.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(false, 40, 10, 1), Attempt(false, 60, 10, 9)}),
      1u);
  // Then the smaller disagreeing fraction.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(false, 60, 10, 5), Attempt(false, 60, 10, 2),
                         Attempt(false, 60, 10, 3)}),
      1u);
  // Ties keep the earlier run.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(true, 60, 10, 0), Attempt(true, 60, 10, 0)}),
      0u);
}

TEST(BuildStagesTest, ProvenanceRecordsSettingsAndTheKeptRun) {
  BuildOptions options;
  options.dataset = "dataset.yaml";
  DatasetManifest manifest;
  manifest.file = "/data/dataset.yaml";
  std::vector<BuildResult::MapperAttempt> attempts = {Attempt(false, 10, 10, 5),
                                                      Attempt(true, 20, 10, 0)};
  attempts[1].setting = {1.0, 2.0};
  attempts[1].kept = true;
  const ModelProvenance p = BuildProvenance(options, manifest, attempts);
  EXPECT_EQ(p.tool_version.rfind("vl-build ", 0), 0u);
  EXPECT_EQ(p.dataset, "/data/dataset.yaml");
  EXPECT_EQ(p.created_utc.size(), 20u);  // YYYY-MM-DDTHH:MM:SSZ.
  const nlohmann::json settings = nlohmann::json::parse(p.settings_json);
  EXPECT_EQ(settings["mapper_runs"], 2);
  EXPECT_DOUBLE_EQ(settings["mapper_init_max_forward_motion"].get<double>(),
                   1.0);
  EXPECT_DOUBLE_EQ(settings["mapper_init_min_tri_angle_deg"].get<double>(),
                   2.0);
  // The default window is in seconds and metres; its frames limit is unused.
  EXPECT_TRUE(settings["window"]["frames"].is_null());
  EXPECT_EQ(settings["window"]["seconds"]["window"],
            options.matching.schedule.window_s);
  EXPECT_EQ(settings["window"]["metres"]["window"],
            options.matching.schedule.window_m);
  EXPECT_EQ(nlohmann::json::parse(BuildSettingsJson(options))["dataset"],
            "dataset.yaml");
}

TEST(BuildStagesTest, ColmapComparisonPresetIsValid) {
  BuildOptions options = BuildOptions::ForColmapComparison();
  options.dataset = "dataset.yaml";
  EXPECT_EQ(options.selection.frame_step, 2);
  EXPECT_EQ(options.matching.schedule.window, 20);
  EXPECT_EQ(options.compression.min_frames, 10);
  EXPECT_EQ(options.compression.descriptors, DescriptorMode::kMean);
  // Its window is in video frames only, its full gap fitted to it.
  EXPECT_EQ(options.matching.schedule.window_s, 0.0);
  EXPECT_EQ(options.matching.schedule.window_m, 0.0);
  EXPECT_EQ(options.matching.schedule.full_gap_frames, 20);
  EXPECT_NO_THROW(options.Check());
}

TEST(BuildStagesTest, UnreadableDatasetIsAFileError) {
  BuildOptions options;
  options.dataset = "/nonexistent/dataset.yaml";
  EXPECT_THROW(ReadBuildInputs(options), FileError);
}

// A walk curving through 90 degrees, mapped every 0.25 s in a model frame
// 0.4 times the world's, rotated and shifted; 1 Hz GPS fixes with
// decimetres of noise; landmarks P0 and P1 passed about 10 m apart.
struct DistanceSurvey {
  BuildInputs inputs;
  Reconstruction reconstruction;
  std::map<int, double> frame_times;
  Sim3d world_from_model;
  double taped_m = 0.0;
};

// With `steady`, the walk is straight at a steady 1.3 m/s instead, swaying
// by centimetres.
DistanceSurvey MakeDistanceSurvey(bool steady = false) {
  const auto world_at = [steady](double t) {
    if (steady) {
      return Eigen::Vector3d(1.3 * t, 0.05 * std::sin(2.0 * t),
                             1.5 + 0.03 * std::sin(7.0 * t));
    }
    const double s = 1.3 * t + 2.0 * std::sin(t / 4.0);
    return Eigen::Vector3d(25.0 * std::sin(s / 25.0),
                           25.0 * (1.0 - std::cos(s / 25.0)), 1.5);
  };
  DistanceSurvey d;
  d.world_from_model = Sim3d(
      2.5, Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(4, -3, 0.5));
  const Sim3d model_from_world = d.world_from_model.Inverse();
  // Upright cameras facing east: right is south, down is down.
  Eigen::Matrix3d world_from_cam;
  world_from_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Quaterniond model_from_cam =
      model_from_world.rotation * Eigen::Quaterniond(world_from_cam);
  for (int i = 0; i <= 160; ++i) {
    const double t = 0.25 * i;
    const Eigen::Vector3d centre = model_from_world * world_at(t);
    d.reconstruction.images[i] =
        ReconstructedImage{i, Rigid3d(model_from_cam, centre).Inverse()};
    d.frame_times[i] = t;
  }
  BuildInputs& in = d.inputs;
  in.manifest.geo_origin = GeoPoint{41.8708, -87.6505, 181.0};
  const EnuFrame enu(*in.manifest.geo_origin);
  for (int k = 0; k <= 40; ++k) {
    Eigen::Vector3d p = world_at(k);
    p.x() += 0.3 * std::sin(1.7 * k);
    p.y() += 0.3 * std::cos(2.3 * k);
    in.gpx.points.push_back(GpxPoint{enu.ToGeo(p), 1.7e9 + k});
  }
  in.gps_file = "survey.gpx";
  in.gps_start_offset_from = "first-fix";
  in.passes = {{"P0", 6.3}, {"P1", 13.9}};
  d.taped_m = (world_at(13.9) - world_at(6.3)).norm();
  in.align = AlignSpec::Parse("distance:P0,P1," + std::to_string(d.taped_m));
  return d;
}

TEST(BuildStagesTest, DistanceAlignmentScalesAndLeavesTheModelLocal) {
  const DistanceSurvey d = MakeDistanceSurvey();
  const AlignmentResult r = AlignToWorld(d.inputs, d.reconstruction,
                                         d.frame_times, AlignmentOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.orientation, "none");
  EXPECT_NEAR(r.world_from_model.scale, 2.5, 0.005 * 2.5);
  EXPECT_EQ(r.world_from_model.translation, Eigen::Vector3d::Zero());
}

TEST(BuildStagesTest, DistanceAlignmentOrientedFromGpsKeepsItsScale) {
  DistanceSurvey d = MakeDistanceSurvey();
  d.inputs.orient = OrientSpec::Parse("gps:survey.gpx");
  const AlignmentResult r = AlignToWorld(d.inputs, d.reconstruction,
                                         d.frame_times, AlignmentOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.method, "distance");
  EXPECT_EQ(r.orientation, "gps");
  EXPECT_EQ(r.gps_offset_from, "first-fix");
  // The scale is the distance's, not the GPS fit's.
  EXPECT_NEAR(r.world_from_model.scale, 2.5, 0.005 * 2.5);
  EXPECT_NEAR(
      r.world_from_model.rotation.angularDistance(d.world_from_model.rotation),
      0.0, 0.02);
  for (const auto& [frame, image] : d.reconstruction.images) {
    const Eigen::Vector3d centre = image.cam_from_world.Inverse().translation;
    EXPECT_LT(
        (r.world_from_model * centre - d.world_from_model * centre).norm(),
        0.3);
  }
}

TEST(BuildStagesTest, GpsClockOffsetIsEstimatedWithItsStandardError) {
  DistanceSurvey d = MakeDistanceSurvey();
  d.inputs.orient = OrientSpec::Parse("gps:survey.gpx");
  d.inputs.gps_offset = GpsOffsetSpec::Parse("auto");
  const AlignmentResult r = AlignToWorld(d.inputs, d.reconstruction,
                                         d.frame_times, AlignmentOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.gps_offset_from, "estimated");
  EXPECT_NEAR(r.gps_offset_s, 0.0, 0.1);  // The fixes start with the video.
  EXPECT_GT(r.gps_offset_sigma_s, 0.0);
  EXPECT_LT(r.gps_offset_sigma_s, 0.2);
}

// A straight walk at a steady speed looks the same to its GPS fixes at any
// clock offset: the estimate is refused, naming the GPX, rather than a
// model shifted along the walk by an offset the noise chose.
TEST(BuildStagesTest, GpsClockOffsetOfASteadyStraightWalkIsRefused) {
  DistanceSurvey d = MakeDistanceSurvey(/*steady=*/true);
  d.inputs.orient = OrientSpec::Parse("gps:survey.gpx");
  d.inputs.gps_offset = GpsOffsetSpec::Parse("auto");
  try {
    AlignToWorld(d.inputs, d.reconstruction, d.frame_times, AlignmentOptions{});
    FAIL() << "a steady straight walk's clock offset was accepted";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("survey.gpx"), std::string::npos) << what;
    EXPECT_NE(what.find("does not fix the GPS clock offset"), std::string::npos)
        << what;
  }
  d.inputs.gps_offset = GpsOffsetSpec::Parse("0");
  EXPECT_TRUE(AlignToWorld(d.inputs, d.reconstruction, d.frame_times,
                           AlignmentOptions{})
                  .ok);
}

// The FileError AlignToWorld throws on the survey's inputs ("" if none).
std::string AlignmentFileError(const DistanceSurvey& d) {
  try {
    AlignToWorld(d.inputs, d.reconstruction, d.frame_times, AlignmentOptions{});
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

// A track too short to fit is the GPX file's problem, and the error says
// which file.
TEST(BuildStagesTest, GpsAlignmentThatCannotFitNamesTheTrack) {
  DistanceSurvey d = MakeDistanceSurvey();
  d.inputs.align = AlignSpec::Parse("gps:survey.gpx");
  d.inputs.gpx.points.resize(1);
  const std::string what = AlignmentFileError(d);
  EXPECT_EQ(what.rfind("survey.gpx: ", 0), 0u) << what;
  EXPECT_NE(what.find("need at least 3 point pairs"), std::string::npos)
      << what;
}

// Control points that cannot fix a similarity (all on one line) are the
// control file's problem, and the error says which file.
TEST(BuildStagesTest, ControlAlignmentThatCannotFitNamesTheFile) {
  DistanceSurvey d = MakeDistanceSurvey();
  d.inputs.align = AlignSpec::Parse("control:control.csv");
  const EnuFrame enu(*d.inputs.manifest.geo_origin);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d xyz(k, 0.0, 0.0);
    d.inputs.control.push_back(
        ControlPoint{"C" + std::to_string(k), xyz, enu.ToGeo(2.0 * xyz)});
  }
  const std::string what = AlignmentFileError(d);
  EXPECT_EQ(what.rfind("control.csv: control alignment failed", 0), 0u) << what;
}

// Landmark passes clicked where nothing was mapped are the clicks file's
// problem.
TEST(BuildStagesTest, DistanceAlignmentThatCannotPlaceAPassNamesTheClicks) {
  DistanceSurvey d = MakeDistanceSurvey();
  d.inputs.manifest.survey.clicks = "survey_clicks.csv";
  d.inputs.passes[1].t = 500.0;  // Long after the last frame (40 s).
  const std::string what = AlignmentFileError(d);
  EXPECT_EQ(what.rfind("survey_clicks.csv: distance alignment: ", 0), 0u)
      << what;
}

// The scene's reconstruction (world frame) with exact tracks and a camera
// path drifted off the straight true one (a sideways bow), as SfM leaves
// it for priors to correct.
Reconstruction DriftedReconstruction(const testing::SyntheticScene& scene) {
  Reconstruction rec;
  rec.camera = scene.camera;
  for (std::size_t f = 0; f < scene.frame_indices.size(); ++f) {
    Rigid3d world_from_cam = scene.world_from_cam[f];
    const double along = world_from_cam.translation.x();
    world_from_cam.translation +=
        Eigen::Vector3d(0.08 * along, 0.02 * along * along, 0.3);
    rec.images[scene.frame_indices[f]] =
        ReconstructedImage{scene.frame_indices[f], world_from_cam.Inverse()};
  }
  std::map<int, ReconstructedPoint> points;
  for (std::size_t f = 0; f < scene.features.size(); ++f) {
    for (std::size_t k = 0; k < scene.point_ids[f].size(); ++k) {
      points[scene.point_ids[f][k]].track.push_back(
          {scene.frame_indices[f], static_cast<int>(k),
           scene.features[f].keypoints[k].xy});
    }
  }
  for (auto& [id, p] : points) {
    if (p.track.size() < 2) continue;
    p.xyz = scene.points[id] + Eigen::Vector3d(0.1, 0.2, -0.1);
    rec.points.push_back(p);
  }
  return rec;
}

// A priors file's per-line sigma reaches the adjustment: a line 2 m off the
// path pulls its camera to it when it claims a millimetre, and not when it
// claims 10 m; lines without their own take the fallback.
TEST(BuildStagesTest, PriorsWeighEachLineBySigma) {
  const testing::SyntheticScene scene =
      testing::MakeSyntheticScene(15, 2, 1.0, 5);
  const Reconstruction drifted = DriftedReconstruction(scene);
  std::map<int, double> frame_times;
  for (const int frame : scene.frame_indices) frame_times[frame] = 0.1 * frame;
  const std::size_t odd = 7;
  auto adjusted_offset = [&](double odd_sigma_m) {
    PriorTrack priors;
    priors.source = "tum";
    for (std::size_t f = 0; f < scene.frame_indices.size(); ++f) {
      StampedPose pose;
      pose.t = frame_times.at(scene.frame_indices[f]);
      pose.world_from_cam = scene.world_from_cam[f];
      pose.has_rotation = false;  // Positions, as priors are.
      if (f == odd) pose.world_from_cam.translation.y() += 2.0;
      priors.positions.push_back(pose);
      priors.sigma_m.push_back(f == odd ? odd_sigma_m : 0.0);
    }
    ThreadPool pool(2);
    const PriorBundleResult r =
        AdjustWithPriors(drifted, priors, 0.05, frame_times, AlignmentOptions(),
                         PriorBundleOptions(), &pool);
    EXPECT_EQ(r.priors_used, 15);
    const Eigen::Vector3d centre =
        r.reconstruction.images.at(scene.frame_indices[odd])
            .cam_from_world.Inverse()
            .translation;
    return (centre - scene.world_from_cam[odd].translation).norm();
  };
  EXPECT_LT(adjusted_offset(10.0), 0.3);
  EXPECT_GT(adjusted_offset(0.001), 1.5);
}

}  // namespace
}  // namespace vl
