// End-to-end checks of the vl-annotate command line: exit codes, one-line
// errors naming the file, and no partial outputs.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "localizer/base/process.h"
#include "localizer/model/model.h"
#include "tests/localizer/base/build_paths.h"

namespace {
namespace fs = std::filesystem;

class VlAnnotate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("vl_annotate_tool_" +
         std::string(
             ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the tool; returns its exit code and keeps its stderr in err_.
  int Run(const std::vector<std::string>& args) {
    vl::ProcessOptions po;
    po.argv = {vl::testing_util::ToolPath("vl-annotate").string()};
    po.argv.insert(po.argv.end(), args.begin(), args.end());
    po.capture_stdout = po.capture_stderr = true;
    const vl::ProcessResult r = vl::RunProcess(po);
    err_ = r.stderr_text;
    return r.exit_code;
  }

  bool HaveFfmpeg() { return Succeeds({"ffmpeg", "-version"}); }

  // Runs a helper program with its output dropped; true if it exits 0.
  static bool Succeeds(const std::vector<std::string>& argv) {
    vl::ProcessOptions po;
    po.argv = argv;
    po.capture_stdout = po.capture_stderr = true;
    return vl::RunProcess(po).ok();
  }

  // A 10 fps, 8 s video whose audio has clicks at 1, 3, 5 and 7 s.
  fs::path MakeWalkVideo(bool with_audio = true, bool silent = false) {
    const int rate = 48000;
    std::vector<float> samples(8 * rate, 0.0f);
    if (!silent) {
      unsigned seed = 1;
      for (float& s : samples) {
        seed = seed * 1664525u + 1013904223u;
        s = 0.004f * (static_cast<float>(seed >> 8) / (1u << 24) - 0.5f);
      }
      for (double t : {1.0, 3.0, 5.0, 7.0}) {
        const long start = std::lround(t * rate);
        for (long i = 0; i < 480; ++i) {
          const double tau = static_cast<double>(i) / rate;
          samples[start + i] +=
              static_cast<float>(0.4 * std::exp(-tau / 0.0015) *
                                 std::sin(2 * std::numbers::pi * 3800.0 * tau));
        }
      }
    }
    const fs::path raw = dir_ / "audio.f32", video = dir_ / "walk.mp4";
    std::ofstream(raw, std::ios::binary)
        .write(reinterpret_cast<const char*>(samples.data()),
               static_cast<std::streamsize>(samples.size() * sizeof(float)));
    std::vector<std::string> command = {
        "ffmpeg", "-y", "-f", "lavfi", "-i", "color=c=gray:s=64x48:r=10:d=8"};
    if (with_audio) {
      command.insert(command.end(), {"-f", "f32le", "-ar", "48000", "-ac", "1",
                                     "-i", raw, "-c:a", "aac"});
    }
    command.insert(command.end(), {"-c:v", "mpeg4", "-shortest", video});
    EXPECT_TRUE(Succeeds(command));
    return video;
  }

  void WriteText(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string P(const std::string& name) { return (dir_ / name).string(); }

  fs::path dir_;
  std::string err_;
};

TEST_F(VlAnnotate, HelpAndUsageErrors) {
  EXPECT_EQ(Run({"--help"}), 0);
  EXPECT_EQ(Run({}), 2);
  EXPECT_EQ(Run({"clicks"}), 2);
  EXPECT_EQ(Run({"frobnicate"}), 2);
  EXPECT_EQ(Run({"align", "--points", "x.csv"}), 2)
      << "needs --json or --model";
}

TEST_F(VlAnnotate, ClicksToGroundTruth) {
  if (!HaveFfmpeg())
    GTEST_SKIP() << "the ffmpeg command-line tool is not installed";
  const fs::path video = MakeWalkVideo();
  WriteText("landmarks.csv", "id,x,y,z\nA,0,0,0\nB,4,0,0\nC,8,0,0\nD,12,0,0\n");
  ASSERT_EQ(Run({"clicks", video.string(), "--out", P("clicks.csv"),
                 "--landmarks", P("landmarks.csv"), "--gt-out", P("gt.txt")}),
            0)
      << err_;
  std::ifstream clicks(dir_ / "clicks.csv");
  std::string line;
  std::getline(clicks, line);
  EXPECT_EQ(line, "index,t,confidence");
  int rows = 0;
  while (std::getline(clicks, line)) ++rows;
  EXPECT_EQ(rows, 4);
  // Frames from 1 s to 7 s at 10 fps, 2 m/s along x; position-only lines
  // with all 8 values (evo reads them).
  std::ifstream gt(dir_ / "gt.txt");
  std::getline(gt, line);
  EXPECT_EQ(line, "# position-only");
  int poses = 0;
  double t = 0, x = 0, y = 0, z = 0;
  while (std::getline(gt, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream values(line);
    values >> t >> x >> y >> z;
    double qx = 1, qy = 1, qz = 1, qw = 0;
    EXPECT_TRUE(values >> qx >> qy >> qz >> qw) << line;
    EXPECT_EQ(qx * qx + qy * qy + qz * qz, 0.0) << line;
    EXPECT_EQ(qw, 1.0) << line;
    if (std::abs(t - 4.0) < 1e-6) EXPECT_NEAR(x, 6.0, 0.01);
    ++poses;
  }
  EXPECT_GE(poses, 60);
  EXPECT_LE(poses, 61);
}

TEST_F(VlAnnotate, HandMadeTimesWithAMissedClick) {
  if (!HaveFfmpeg())
    GTEST_SKIP() << "the ffmpeg command-line tool is not installed";
  const fs::path video = MakeWalkVideo();
  WriteText("landmarks.csv",
            "id,x,y,z\nA,0,0,0\nB,4,0,0\nC,8,0,0\nD,12,0,0\nE,16,0,0\n");
  WriteText("times.txt", "1.0\n2.5\n2.6\n4.0\n7.0\n");  // 2.6: a double press.
  ASSERT_EQ(Run({"clicks", video.string(), "--times", P("times.txt"), "--out",
                 P("clicks.csv"), "--landmarks", P("landmarks.csv"), "--gt-out",
                 P("gt.txt")}),
            0)
      << err_;
  std::ifstream gt(dir_ / "gt.txt");
  std::stringstream text;
  text << gt.rdbuf();
  EXPECT_NE(text.str().find("# missed click: landmark D"), std::string::npos)
      << text.str();
  EXPECT_NE(err_.find("missed click"), std::string::npos) << err_;
}

TEST_F(VlAnnotate, ClickMismatchLeavesNoOutputs) {
  if (!HaveFfmpeg())
    GTEST_SKIP() << "the ffmpeg command-line tool is not installed";
  const fs::path video = MakeWalkVideo();
  WriteText("landmarks.csv", "id,x,y,z\nA,0,0,0\nB,4,0,0\nC,8,0,0\n");
  EXPECT_EQ(Run({"clicks", video.string(), "--out", P("clicks.csv"),
                 "--landmarks", P("landmarks.csv"), "--gt-out", P("gt.txt")}),
            1);
  EXPECT_NE(err_.find("landmarks.csv"), std::string::npos) << err_;
  EXPECT_NE(err_.find("4 clicks for 3 landmarks"), std::string::npos) << err_;
  EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "clicks.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "gt.txt"));
}

TEST_F(VlAnnotate, VideoWithoutAudioOrSilentAudioFails) {
  if (!HaveFfmpeg())
    GTEST_SKIP() << "the ffmpeg command-line tool is not installed";
  fs::path video = MakeWalkVideo(false);
  EXPECT_EQ(Run({"clicks", video.string(), "--out", P("c.csv")}), 1);
  EXPECT_NE(err_.find("walk.mp4: has no audio track"), std::string::npos)
      << err_;
  video = MakeWalkVideo(true, true);
  EXPECT_EQ(Run({"clicks", video.string(), "--out", P("c.csv")}), 1);
  EXPECT_NE(err_.find("silent"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "c.csv"));
}

TEST_F(VlAnnotate, MalformedInputsNameFileAndLine) {
  fs::create_directories(dir_ / "photos");
  WriteText("path.csv", "x,y,z\n0,0,0\n1,oops,0\n");
  EXPECT_EQ(
      Run({"marks", P("photos"), "--path", P("path.csv"), "--out", P("m.csv")}),
      1);
  EXPECT_NE(err_.find("path.csv: line 3"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "m.csv"));

  WriteText(
      "cp.csv",
      "id,x,y,z,lat,lon,alt\na,0,0,0,41,-87,180\nb,1,0,0,41.00001,-87,180\n");
  EXPECT_EQ(Run({"align", "--points", P("cp.csv"), "--json", P("a.json")}), 1);
  EXPECT_NE(err_.find("at least 3"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));

  WriteText("bad_range.csv", "id,x,y,z,lat,lon,alt\na,0,0,0,41,-187,180\n");
  EXPECT_EQ(
      Run({"align", "--points", P("bad_range.csv"), "--json", P("a.json")}), 1);
  EXPECT_NE(err_.find("bad_range.csv: line 2"), std::string::npos) << err_;

  WriteText("empty.csv", "");
  EXPECT_EQ(Run({"align", "--points", P("empty.csv"), "--json", P("a.json")}),
            1);
  EXPECT_NE(err_.find("empty.csv"), std::string::npos) << err_;
}

TEST_F(VlAnnotate, AlignAndExport) {
  WriteText("cp.csv",
            "id,x,y,z,lat,lon,alt\n"
            "a,0,0,0,41.0,-87.0,180\n"
            "b,100,0,0,41.0,-86.99881,180\n"
            "c,0,100,0,41.0009,-87.0,180\n"
            "d,100,100,5,41.0009,-86.99881,185\n");
  ASSERT_EQ(Run({"align", "--points", P("cp.csv"), "--origin", "41,-87,180",
                 "--json", P("a.json")}),
            0)
      << err_;
  EXPECT_TRUE(fs::exists(dir_ / "a.json"));
  WriteText("traj.txt", "0 0 0 0 0 0 0 1\n1 10 5 1 0 0 0 1\n");
  ASSERT_EQ(Run({"export", P("traj.txt"), "--origin", "41,-87,180", "--gpx",
                 P("t.gpx"), "--geojson", P("t.geojson"), "--kml", P("t.kml")}),
            0)
      << err_;
  EXPECT_TRUE(fs::exists(dir_ / "t.gpx"));
  EXPECT_TRUE(fs::exists(dir_ / "t.geojson"));
  EXPECT_TRUE(fs::exists(dir_ / "t.kml"));
  EXPECT_EQ(
      Run({"export", P("traj.txt"), "--origin", "41,-87", "--gpx", P("u.gpx")}),
      2);
  EXPECT_FALSE(fs::exists(dir_ / "u.gpx"));
}

TEST_F(VlAnnotate, AlignRewritesAModelsTransform) {
  vl::Model model;
  model.camera = vl::Camera::Pinhole(64, 48, 50, 50, 31.5, 23.5);
  model.points = {{1, 2, 3}};
  model.observations = {1};
  vl::SaveModel(dir_ / "in.vlm", model);
  // Model frame = ENU about the origin, scaled by 0.5 (model units are 2 m).
  WriteText("cp.csv",
            "id,x,y,z,lat,lon,alt\n"
            "a,0,0,0,41.0,-87.0,180\n"
            "b,50,0,0,41.0,-86.99881,180\n"
            "c,0,50,0,41.0009,-87.0,180\n"
            "d,50,50,2.5,41.0009,-86.99881,185\n");
  ASSERT_EQ(Run({"align", "--points", P("cp.csv"), "--origin", "41,-87,180",
                 "--model", P("in.vlm"), "--out", P("out.vlm")}),
            0)
      << err_;
  const vl::Model out = vl::LoadModel(dir_ / "out.vlm");
  EXPECT_NEAR(out.world_from_model.scale, 2.0, 0.01);
  ASSERT_TRUE(out.geo_origin.has_value());
  EXPECT_NEAR(out.geo_origin->lat, 41.0, 1e-12);
  ASSERT_EQ(out.points.size(), 1u);
  EXPECT_EQ(Run({"align", "--points", P("cp.csv"), "--model", P("missing.vlm"),
                 "--out", P("out2.vlm")}),
            1);
  EXPECT_NE(err_.find("missing.vlm"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "out2.vlm"));
}

}  // namespace
