// vl-data import video end to end: a synthetic walk (vl-synth --quick) with
// clicks on its audio track imported as the user's own recording, then
// vl-build --align distance on the import (the scale against the walk's
// exact ground truth), and vl-localize on an imported query.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "groundtruth/synth/board_render.h"
#include "localizer/base/csv.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/calibration/calibration.h"
#include "localizer/dataset/landmark_passes.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/similarity.h"
#include "localizer/geometry/tum.h"
#include "localizer/mapping/alignment.h"
#include "localizer/model/model.h"
#include "tests/localizer/base/run_tool.h"
#include "tests/localizer/base/temp_dir.h"
#include "tests/localizer/calibration/board_views.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

using vl::testing_util::RunTool;

class ImportVideoTest : public ::testing::Test {
 protected:
  // One synthetic street for every test of the suite.
  static void SetUpTestSuite() {
    synth_ =
        new fs::path(fs::temp_directory_path() /
                     ("vl_import_video_synth_" + std::to_string(getpid())));
    fs::remove_all(*synth_);
    const ProcessResult r =
        RunTool("vl-synth", {"--world", "street", "--quick", "--seed", "2",
                             "--force", "--out", synth_->string()});
    ASSERT_TRUE(r.ok()) << r.stderr_text;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*synth_);
    delete synth_;
  }
  void SetUp() override { dir_ = testing_util::TempDir("vl_import_video"); }
  void TearDown() override { fs::remove_all(dir_); }

  std::string S(const std::string& name) const {
    return (*synth_ / name).string();
  }
  std::string P(const std::string& name) const {
    return (dir_ / name).string();
  }
  // The same-day walk (it has clicks) as the survey, the different-day one
  // as the query "walk".
  ProcessResult Import(const std::vector<std::string>& more = {}) const {
    std::vector<std::string> args = {"import",
                                     "video",
                                     S("query_same_day.mp4"),
                                     "--out",
                                     P("import"),
                                     "--camera",
                                     S("camera.yaml"),
                                     "--query",
                                     "walk=" + S("query_different_day.mp4"),
                                     "--gpx",
                                     S("survey.gpx"),
                                     "--landmarks",
                                     S("landmarks.csv"),
                                     "--marks",
                                     S("marks"),
                                     "--path",
                                     S("path.csv")};
    args.insert(args.end(), more.begin(), more.end());
    return RunTool("vl-data", args);
  }

  static fs::path* synth_;
  fs::path dir_;
};
fs::path* ImportVideoTest::synth_ = nullptr;

TEST_F(ImportVideoTest, WritesADatasetTheToolsTake) {
  const ProcessResult r = Import();
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const DatasetManifest m = ReadDatasetManifest(dir_ / "import/dataset.yaml");
  EXPECT_EQ(m.survey.video, dir_ / "import/survey.mp4");
  EXPECT_EQ(m.survey.gps, dir_ / "import/survey.gpx");
  ASSERT_TRUE(m.geo_origin.has_value());
  EXPECT_NEAR(m.geo_origin->lat, 41.8708, 1e-3);
  ASSERT_EQ(m.queries.size(), 1u);
  EXPECT_EQ(m.queries[0].name, "walk");
  ASSERT_TRUE(m.marks.has_value());
  EXPECT_TRUE(fs::is_directory(m.marks->photos));
  // The click on the audio track is the pole's pass, within 20 ms.
  const std::vector<LandmarkPass> passes = ReadLandmarkPasses(m);
  const CsvTable truth = ReadCsv(S("query_same_day_clicks.csv"));
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_EQ(passes[0].id, "pole1");
  EXPECT_NEAR(passes[0].t, truth.Values("t").front(), 0.02);
  // A second import into the folder is refused, with --force it replaces.
  EXPECT_EQ(Import().exit_code, 1);
  EXPECT_TRUE(Import({"--force"}).ok());
}

TEST_F(ImportVideoTest, ReferenceTrajectoriesBecomeTheGroundTruth) {
  const ProcessResult r =
      Import({"--ground-truth", "survey=" + S("query_same_day_gt.txt"),
              "--ground-truth", "walk=" + S("query_different_day_gt.txt")});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const DatasetManifest m = ReadDatasetManifest(dir_ / "import/dataset.yaml");
  EXPECT_EQ(m.survey.ground_truth, dir_ / "import/survey_gt.txt");
  EXPECT_EQ(ReadFile(m.survey.ground_truth),
            ReadFile(S("query_same_day_gt.txt")));
  ASSERT_EQ(m.queries.size(), 1u);
  EXPECT_EQ(ReadFile(m.queries[0].ground_truth),
            ReadFile(S("query_different_day_gt.txt")));
  // A name that is neither the survey nor a query is a usage error.
  EXPECT_EQ(Import({"--force", "--ground-truth",
                    "other=" + S("query_same_day_gt.txt")})
                .exit_code,
            2);
}

TEST_F(ImportVideoTest, BadInputIsAnErrorWritingNothing) {
  ProcessResult r = RunTool(
      "vl-data",
      {"import", "video", S("query_same_day.mp4"), "--out", P("import")});
  EXPECT_EQ(r.exit_code, 2);  // No camera.
  EXPECT_NE(r.stderr_text.find("--camera"), std::string::npos) << r.stderr_text;
  std::ofstream(dir_ / "not_a_video.mp4") << "text\n";
  r = RunTool("vl-data", {"import", "video", P("not_a_video.mp4"), "--out",
                          P("import"), "--camera", S("camera.yaml")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("not_a_video.mp4"), std::string::npos)
      << r.stderr_text;
  r = Import({"--query", "bad"});
  EXPECT_EQ(r.exit_code, 2);
  r = Import({"--query", "../up=" + S("query_same_day.mp4")});
  EXPECT_EQ(r.exit_code, 2);
  r = Import({"--query", "walk=" + S("query_same_day.mp4")});  // Twice.
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "import"));
}

// A stated rolling-shutter read-out goes into the imported camera, sweeping
// the stored rows (this video has no rotation tag: top to bottom); a
// negative one is a usage error.
TEST_F(ImportVideoTest, WritesTheStatedRollingShutterIntoTheCamera) {
  ProcessResult r = Import({"--rolling-shutter-s", "-0.01"});
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir_ / "import"));
  r = Import({"--rolling-shutter-s", "0.025"});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const Camera camera = ReadCameraYaml(dir_ / "import/camera.yaml");
  EXPECT_DOUBLE_EQ(camera.readout_s, 0.025);
  EXPECT_EQ(camera.readout, Camera::Readout::kTopToBottom);
  r = Import({"--force"});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  EXPECT_EQ(ReadCameraYaml(dir_ / "import/camera.yaml").readout_s, 0.0);
}

// The survey's clicks replaced by two hand-made passes `taped` metres apart
// on the walk's ground truth; returns that distance, or 0 unless both lie
// within the walk's video (beyond its last frame the ground truth would
// give that frame's position, not the click's).
double TwoPasses(const fs::path& import, const fs::path& gt_file, double ta,
                 double tb) {
  std::ofstream(import / "landmarks.csv") << "id,distance_m\nA,0\nB,1\n";
  std::ofstream(import / "survey_clicks.csv")
      << "index,t\n0," << ta << "\n1," << tb << "\n";
  const Trajectory gt = ReadTum(gt_file);
  const auto inside = [&](double t) {
    return t >= gt.front().t && t <= gt.back().t;
  };
  EXPECT_TRUE(inside(ta) && inside(tb))
      << ta << " s or " << tb << " s is outside " << gt_file << "'s "
      << gt.front().t << " to " << gt.back().t << " s";
  if (!inside(ta) || !inside(tb)) return 0.0;
  const auto a = PositionAt(gt, ta, 0.2), b = PositionAt(gt, tb, 0.2);
  return (*a - *b).norm();
}

// The scale of the similarity from a model's camera centres to the ground
// truth at their times (1 for a model in metres).
double ScaleAgainstTruth(const fs::path& model_file, const fs::path& gt_file) {
  const Model model = LoadModel(model_file);
  const Trajectory gt = ReadTum(gt_file);
  std::vector<Eigen::Vector3d> mapped, truth;
  for (const ModelFrame& f : model.frames) {
    const auto p = PositionAt(gt, f.timestamp, 0.01);
    if (!p) continue;
    mapped.push_back(model.world_from_model *
                     f.cam_from_model.Inverse().translation);
    truth.push_back(*p);
  }
  EXPECT_GT(mapped.size(), 10u);
  const Sim3Result fit = EstimateSim3(mapped, truth);
  EXPECT_TRUE(fit.ok()) << fit.message;
  return fit.dst_from_src.scale;
}

TEST_F(ImportVideoTest, BuildsWithDistanceAlignmentAndLocalizes) {
  ASSERT_TRUE(Import().ok());
  const fs::path import = dir_ / "import";
  const double taped = TwoPasses(import, S("query_same_day_gt.txt"), 1.0, 7.5);
  ASSERT_GT(taped, 5.0);
  const std::string dataset = (import / "dataset.yaml").string();
  for (const std::string bad :
       {"distance:A,A,5", "distance:A,B,0", "distance:A,B,-3"}) {
    const ProcessResult r =
        RunTool("vl-build",
                {"--dataset", dataset, "--align", bad, "--out", P("m.vlm")});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.stderr_text;
  }
  ProcessResult r = RunTool(
      "vl-build",
      {"--dataset", dataset, "--align", "distance:A,Z,5", "--out", P("m.vlm")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("landmarks.csv"), std::string::npos)
      << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));

  r = RunTool("vl-build",
              {"--dataset", dataset, "--align",
               "distance:A,B," + FormatGeneral(taped, 9), "--out", P("m.vlm"),
               "--frame-step", "3", "--report", P("build.json")});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(dir_ / "build.json"));
  EXPECT_EQ(report["alignment"]["method"], "distance");
  EXPECT_EQ(report["alignment"]["orientation"], "none");
  // The scaled model's camera centres against the walk's ground truth: the
  // similarity between them has scale 1 within 1%.
  const double scale =
      ScaleAgainstTruth(dir_ / "m.vlm", S("query_same_day_gt.txt"));
  std::printf("distance alignment: %.2f m taped, scale error %.3f%%\n", taped,
              100.0 * std::abs(scale - 1.0));
  EXPECT_NEAR(scale, 1.0, 0.01);

  r = RunTool("vl-localize", {"--model", P("m.vlm"), "--dataset", dataset,
                              "--query", "walk", "--out", P("walk.txt")});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  EXPECT_FALSE(ReadTum(dir_ / "walk.txt").empty());
}

// The known-distance target on the phone preset (vl-synth --phone, its
// true lens): two clicks about 10 m apart on the survey's walk, and the
// scale error of the model vl-build --align distance makes from their taped
// distance, printed: within the target's 0.5%. The second click is near the
// video's end, after the last mapped frame (only every third frame is
// mapped), where the alignment extrapolates the walker's position; taken as
// that frame's own, the scale misses the bound.
TEST_F(ImportVideoTest, PhoneSurveyScaledByATapedDistance) {
  const fs::path phone = dir_ / "phone";
  ProcessResult r = RunTool(
      "vl-synth", {"--world", "street", "--quick", "--seed", "2", "--phone",
                   "--survey-only", "--out", phone.string()});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  // Its survey's soundtrack clicks at the landmark: the manifest names the
  // landmarks and survey clicks, which TwoPasses then replaces.
  r = RunTool("vl-data",
              {"import", "video", (phone / "survey.mp4").string(), "--out",
               P("import"), "--camera", (phone / "camera_true.yaml").string(),
               "--landmarks", (phone / "landmarks.csv").string()});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const fs::path import = dir_ / "import";
  const fs::path gt = phone / "survey_gt.txt";
  const double taped = TwoPasses(import, gt, 0.7, 7.75);
  ASSERT_GT(taped, 9.5);
  r = RunTool("vl-build", {"--dataset", (import / "dataset.yaml").string(),
                           "--align", "distance:A,B," + FormatGeneral(taped, 9),
                           "--out", P("m.vlm"), "--frame-step", "3"});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const double scale = ScaleAgainstTruth(dir_ / "m.vlm", gt);
  std::printf("phone distance alignment: %.2f m taped, scale error %.3f%%\n",
              taped, 100.0 * std::abs(scale - 1.0));
  EXPECT_NEAR(scale, 1.0, 0.005);
}

// An 8 s grey 64x48 video with clicks at 1, 3, 5 and 7 s on its audio track.
fs::path MakeClickedVideo(const fs::path& dir) {
  const int rate = 48000;
  std::vector<float> samples(8 * rate, 0.0f);
  unsigned seed = 1;
  for (float& s : samples) {
    seed = seed * 1664525u + 1013904223u;
    s = 0.004f * (static_cast<float>(seed >> 8) / (1u << 24) - 0.5f);
  }
  for (double t : {1.0, 3.0, 5.0, 7.0}) {
    const long start = std::lround(t * rate);
    for (long i = 0; i < 480; ++i) {
      const double tau = static_cast<double>(i) / rate;
      samples[start + i] += static_cast<float>(
          0.4 * std::exp(-tau / 0.0015) * std::sin(2 * M_PI * 3800.0 * tau));
    }
  }
  const fs::path raw = dir / "audio.f32", video = dir / "walk.mp4";
  std::ofstream(raw, std::ios::binary)
      .write(reinterpret_cast<const char*>(samples.data()),
             static_cast<std::streamsize>(samples.size() * sizeof(float)));
  ProcessOptions po;
  po.argv = {"ffmpeg",    "-y",          "-f",
             "lavfi",     "-i",          "color=c=gray:s=64x48:r=10:d=8",
             "-f",        "f32le",       "-ar",
             "48000",     "-ac",         "1",
             "-i",        raw.string(),  "-c:a",
             "aac",       "-c:v",        "mpeg4",
             "-shortest", video.string()};
  po.capture_stdout = po.capture_stderr = true;
  EXPECT_TRUE(RunProcess(po).ok());
  return video;
}

TEST_F(ImportVideoTest, QueryClicksAtTheLandmarksGiveItsGroundTruth) {
  const fs::path video = MakeClickedVideo(dir_);
  std::ofstream(dir_ / "camera.yaml")
      << "model: PINHOLE\nwidth: 64\nheight: 48\nfx: 50\nfy: 50\ncx: 31.5\n"
         "cy: 23.5\n";
  std::ofstream(dir_ / "landmarks.csv")
      << "id,x,y,z\nA,0,0,0\nB,4,0,0\nC,8,0,0\nD,12,0,0\n";
  const ProcessResult r =
      RunTool("vl-data", {"import", "video", video.string(), "--out",
                          P("import"), "--camera", P("camera.yaml"), "--query",
                          "walk=" + video.string(), "--landmarks",
                          P("landmarks.csv"), "--height-m", "1.5"});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const DatasetManifest m = ReadDatasetManifest(dir_ / "import/dataset.yaml");
  EXPECT_EQ(ReadLandmarkPasses(m).size(), 4u);
  ASSERT_EQ(m.queries.size(), 1u);
  ASSERT_FALSE(m.queries[0].ground_truth.empty());
  // Constant pace between the clicks: 2 m/s from A at 1 s, 1.5 m up.
  const Trajectory gt = ReadTum(m.queries[0].ground_truth);
  const auto p = PositionAt(gt, 4.0, 0.01);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 6.0, 0.05);
  EXPECT_NEAR(p->z(), 1.5, 1e-9);
  EXPECT_NE(r.stdout_text.find("walk: 80 frames, 60 with ground truth"),
            std::string::npos)
      << r.stdout_text;
}

// A grey video of `seconds` at 10 fps, w x h pixels, without audio, with
// the container's creation time if given.
fs::path MakeGreyVideo(const fs::path& video, int w, int h, int seconds,
                       const std::string& creation_time = "") {
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  ProcessOptions po;
  po.argv = {
      "ffmpeg", "-y",
      "-f",     "lavfi",
      "-i",     "color=c=gray:s=" + size + ":r=10:d=" + std::to_string(seconds),
      "-c:v",   "mpeg4"};
  if (!creation_time.empty()) {
    po.argv.push_back("-metadata");
    po.argv.push_back("creation_time=" + creation_time);
  }
  po.argv.push_back(video.string());
  po.capture_stdout = po.capture_stderr = true;
  EXPECT_TRUE(RunProcess(po).ok());
  return video;
}

TEST_F(ImportVideoTest, CalibratesTheCameraFromBoardViews) {
  Camera truth = Camera::Pinhole(640, 480, 520.0, 520.0, 322.0, 237.5);
  truth.model = Camera::Model::kOpenCV;
  truth.k1 = -0.12;
  truth.k2 = 0.05;
  const CalibrationBoard board =
      CalibrationBoard::Parse("checkerboard:9x7:0.03");
  const fs::path views =
      testing::WriteBoardViews("import_video_" + std::to_string(::getpid()),
                               synth::BoardRenderer(truth, board),
                               synth::BoardViewPoses(board, 12, 0.42));
  const fs::path survey = MakeGreyVideo(dir_ / "walk.mp4", 640, 480, 2);
  ProcessResult r =
      RunTool("vl-data", {"import", "video", survey.string(), "--out",
                          P("import"), "--calibration", views.string(),
                          "--board", "checkerboard:9x7:0.03"});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const Camera c = ReadCameraYaml(dir_ / "import/camera.yaml");
  EXPECT_EQ(c.source, "calibration");
  EXPECT_LT(c.rms_px, 0.3);
  EXPECT_NEAR(c.fx / truth.fx, 1.0, 0.005);
  EXPECT_NEAR(c.k1, truth.k1, 0.01);
  // The calibration's frames are not the survey's: an error naming it.
  const fs::path small = MakeGreyVideo(dir_ / "small.mp4", 64, 48, 2);
  r = RunTool("vl-data", {"import", "video", small.string(), "--out",
                          P("import2"), "--calibration", views.string(),
                          "--board", "checkerboard:9x7:0.03"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find(views.string()), std::string::npos)
      << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir_ / "import2"));
  // --calibration without --board is a usage error.
  r = RunTool("vl-data", {"import", "video", survey.string(), "--out",
                          P("import2"), "--calibration", views.string()});
  EXPECT_EQ(r.exit_code, 2);
  fs::remove_all(views);
}

TEST_F(ImportVideoTest, GpsTrackOutsideTheSurveyTimeIsAnError) {
  // The synthetic track was logged in 2024; this survey was filmed in 2020.
  const fs::path survey = MakeGreyVideo(dir_ / "walk.mp4", 640, 360, 2,
                                        "2020-01-01T12:00:00.000000Z");
  ProcessResult r = RunTool(
      "vl-data", {"import", "video", survey.string(), "--out", P("import"),
                  "--camera", S("camera.yaml"), "--gpx", S("survey.gpx")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.stderr_text.find("survey.gpx"), std::string::npos)
      << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("does not overlap"), std::string::npos)
      << r.stderr_text;
  EXPECT_FALSE(fs::exists(dir_ / "import"));
}

}  // namespace
}  // namespace vl
