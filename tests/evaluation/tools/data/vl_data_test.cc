// Runs the vl-data binary: exit codes and messages per docs/command_line.md.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/dataset/manifest.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/base/run_tool.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

ProcessResult VlData(const std::vector<std::string>& args) {
  return testing_util::RunTool(vl::testing_util::ToolPath("vl-data").string(),
                               args);
}

std::vector<std::string> With(std::vector<std::string> args,
                              const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

fs::path MakeKitti(const fs::path& root) {
  const fs::path seq = root / "sequences" / "03";
  fs::create_directories(seq / "image_0");
  fs::create_directories(root / "poses");
  std::ofstream(seq / "calib.txt") << "P0: 100 0 15.5 0 0 100 11.5 0 0 0 1 0\n";
  std::ofstream times(seq / "times.txt");
  std::ofstream poses(root / "poses" / "03.txt");
  for (int i = 0; i < 4; ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    cv::imwrite((seq / "image_0" / name).string(),
                cv::Mat(24, 32, CV_8UC1, cv::Scalar(i)));
    times << 0.1 * i << "\n";
    poses << "1 0 0 " << i << " 0 1 0 0 0 0 1 " << 2 * i << "\n";
  }
  return root;
}

TEST(VlData, ExitCodes) {
  const fs::path dir = testing_util::TempDir("vl_data_tool");
  EXPECT_EQ(VlData({"--help"}).exit_code, 0);
  EXPECT_EQ(VlData({"import", "--help"}).exit_code, 0);
  ProcessResult run = VlData({});
  EXPECT_EQ(run.exit_code, 2);
  run = VlData({"import", "nuscenes", dir, "--out", dir / "o"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.stderr_text.find("nuscenes"), std::string::npos)
      << run.stderr_text;
  run = VlData({"import", "kitti", dir / "none", "--out", dir / "o"});
  EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
  run = VlData({"import", "kitti", dir, "--out", dir / "o"});
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;  // No KITTI layout inside.
  EXPECT_NE(run.stderr_text.find("vl-data: error: "), std::string::npos)
      << run.stderr_text;
}

TEST(VlData, ImportsKitti) {
  const fs::path dir = testing_util::TempDir("vl_data_tool");
  const fs::path root = MakeKitti(dir / "kitti");
  const std::vector<std::string> base = {"import", "kitti", root,
                                         "03",     "--out", dir / "out"};
  ProcessResult run = VlData(With(base, {"--survey", "0:3", "--query", "3:4"}));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const DatasetManifest m = ReadDatasetManifest(dir / "out" / "dataset.yaml");
  EXPECT_EQ(m.name, "kitti-03");
  EXPECT_EQ(m.Query("query").kind, "continuous");
  EXPECT_NE(ReadFile(m.Query("query").ground_truth)
                .find("0.300000 3.000000000 0.000000000 6"),
            std::string::npos);

  run = VlData(base);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.stderr_text.find("--force"), std::string::npos)
      << run.stderr_text;
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
      << run.stderr_text;
  EXPECT_EQ(VlData(With(base, {"--force"})).exit_code, 0);
  EXPECT_EQ(VlData(With(base, {"--survey", "0:3", "--force"})).exit_code, 2);
  EXPECT_EQ(VlData(With(base, {"--survey", "0:3", "--query", "3:9", "--force"}))
                .exit_code,
            2);
}

}  // namespace
}  // namespace vl
