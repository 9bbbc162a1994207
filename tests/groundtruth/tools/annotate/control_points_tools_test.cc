// vl-build --align control:FILE and vl-annotate align --points FILE read
// control points with one parser: the same files are accepted or rejected by
// both, with the same one-line error naming the file and line.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "localizer/base/process.h"
#include "localizer/geometry/camera.h"
#include "tests/localizer/base/run_tool.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

using testing_util::RunTool;

class ControlPointsTools : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vl_control_points_tools_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "frames");
    WriteCameraYaml(dir_ / "camera.yaml",
                    Camera::Pinhole(64, 48, 50, 50, 31.5, 23.5));
    // A survey with no frames: vl-build reads the control points before
    // it decodes anything, then stops at the empty survey.
    std::ofstream(dir_ / "dataset.yaml")
        << "name: t\ncamera: camera.yaml\n"
           "geo_origin: {lat: 41.8708, lon: -87.6505, alt: 181}\n"
           "survey:\n  video: frames\n  fps: 10\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  ProcessResult Build(const fs::path& points) {
    return RunTool("vl-build", {"--dataset", (dir_ / "dataset.yaml").string(),
                                "--align", "control:" + points.string(),
                                "--out", (dir_ / "m.vlm").string()});
  }
  ProcessResult Annotate(const fs::path& points) {
    return RunTool("vl-annotate", {"align", "--points", points.string(),
                                   "--json", (dir_ / "align.json").string()});
  }

  fs::path dir_;
};

TEST_F(ControlPointsTools, BothRejectTheSameFilesWithTheSameError) {
  const std::string header = "id,x,y,z,lat,lon,alt\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"empty.csv", ""},
      {"header_only.csv", header},
      {"missing_column.csv", "id,x,y,z,lat,lon\na,0,0,0,41.87,-87.65\n"},
      {"not_a_number.csv",
       header + "a,0,0,0,41.87,-87.65,181\nb,1,x,0,41,-87,1\n"},
      {"out_of_range.csv",
       header + "a,0,0,0,41.87,-87.65,181\nb,1,0,0,95,-87,1\n"},
      {"short_row.csv", header + "a,0,0,0,41.87,-87.65\n"},
      {"open_quote.csv", header + "\"a,0,0,0,41.87,-87.65,181\n"},
  };
  for (const auto& [name, text] : bad) {
    const fs::path file = Write(name, text);
    const ProcessResult build = Build(file), annotate = Annotate(file);
    EXPECT_EQ(build.exit_code, 1) << name << ": " << build.stderr_text;
    EXPECT_EQ(annotate.exit_code, 1) << name << ": " << annotate.stderr_text;
    // The parser's message, after each tool's "vl-xxx: error: " prefix.
    const std::size_t at = build.stderr_text.find(file.string());
    ASSERT_NE(at, std::string::npos) << name << ": " << build.stderr_text;
    const std::string message = build.stderr_text.substr(at);
    EXPECT_NE(annotate.stderr_text.find(message), std::string::npos)
        << name << ": vl-build said " << build.stderr_text
        << "vl-annotate said " << annotate.stderr_text;
    EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
    EXPECT_FALSE(fs::exists(dir_ / "align.json"));
  }
}

TEST_F(ControlPointsTools, BothAcceptTheSameFiles) {
  // Columns in another order, a comment, blanks, CRLF and a quoted note
  // holding a comma.
  const fs::path file =
      Write("good.csv",
            "# four corners\r\nid, lat, lon, alt, x, y, z, note\r\n"
            "a,41.8708,-87.6505,181,0,0,0,\"kerb, north\"\r\n"
            "b,41.8708,-87.6493,181,100,0,0,\r\n"
            "c,41.8717,-87.6505,181,0,100,0,\r\n"
            "d,41.8717,-87.6493,182,100,100,1,\r\n");
  const ProcessResult annotate = Annotate(file);
  EXPECT_EQ(annotate.exit_code, 0) << annotate.stderr_text;
  EXPECT_TRUE(fs::exists(dir_ / "align.json"));
  // vl-build gets past the control points and stops at the empty survey.
  const ProcessResult build = Build(file);
  EXPECT_EQ(build.exit_code, 1) << build.stderr_text;
  EXPECT_EQ(build.stderr_text.find(file.string()), std::string::npos)
      << build.stderr_text;
  EXPECT_NE(build.stderr_text.find("frames"), std::string::npos)
      << build.stderr_text;
}

}  // namespace
}  // namespace vl
