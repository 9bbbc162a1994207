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

namespace vl {
namespace {
namespace fs = std::filesystem;

struct ToolRun {
  int code = -1;
  std::string err;
};

ToolRun RunBinary(const std::string& tool,
                  const std::vector<std::string>& args) {
  ProcessOptions po;
  po.argv = {std::string(VL_BINARY_DIR) + "/bin/" + tool};
  po.argv.insert(po.argv.end(), args.begin(), args.end());
  po.capture_stdout = po.capture_stderr = true;
  const ProcessResult r = RunProcess(po);
  return {r.exit_code, r.stderr_text};
}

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
  ToolRun Build(const fs::path& points) {
    return RunBinary("vl-build", {"--dataset", (dir_ / "dataset.yaml").string(),
                                  "--align", "control:" + points.string(),
                                  "--out", (dir_ / "m.vlm").string()});
  }
  ToolRun Annotate(const fs::path& points) {
    return RunBinary("vl-annotate", {"align", "--points", points.string(),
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
    const ToolRun build = Build(file), annotate = Annotate(file);
    EXPECT_EQ(build.code, 1) << name << ": " << build.err;
    EXPECT_EQ(annotate.code, 1) << name << ": " << annotate.err;
    // The parser's message, after each tool's "vl-xxx: error: " prefix.
    const std::size_t at = build.err.find(file.string());
    ASSERT_NE(at, std::string::npos) << name << ": " << build.err;
    const std::string message = build.err.substr(at);
    EXPECT_NE(annotate.err.find(message), std::string::npos)
        << name << ": vl-build said " << build.err << "vl-annotate said "
        << annotate.err;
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
  const ToolRun annotate = Annotate(file);
  EXPECT_EQ(annotate.code, 0) << annotate.err;
  EXPECT_TRUE(fs::exists(dir_ / "align.json"));
  // vl-build gets past the control points and stops at the empty survey.
  const ToolRun build = Build(file);
  EXPECT_EQ(build.code, 1) << build.err;
  EXPECT_EQ(build.err.find(file.string()), std::string::npos) << build.err;
  EXPECT_NE(build.err.find("frames"), std::string::npos) << build.err;
}

}  // namespace
}  // namespace vl
