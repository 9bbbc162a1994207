// End-to-end tests of the vl-catalogue binary: add, list, find, remove, exit
// codes, a corrupt index, two writers at once, and the choice among the
// synthetic street, the cafe and KITTI 07 from a query's position.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/tum.h"
#include "localizer/model/model.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/model/test_util.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

fs::path Bin(const std::string& tool) {
  return vl::testing_util::ToolPath(tool);
}

fs::path DataDir() {
  if (const char* env = std::getenv("VL_DATA_DIR")) return env;
  return vl::testing_util::SourceDir() / ".." / "shared" / "datasets";
}

ProcessResult RunTool(const std::string& tool,
                      const std::vector<std::string>& args) {
  ProcessOptions options;
  options.argv = {Bin(tool).string()};
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.capture_stdout = true;
  options.capture_stderr = true;
  options.timeout_s = 600;
  return RunProcess(options);
}

ProcessResult Catalogue(const std::vector<std::string>& args) {
  return RunTool("vl-catalogue", args);
}

// A model whose survey camera centres are `world` (local ENU about `origin`;
// no origin: an unaligned model).
Model ModelAlong(const std::optional<GeoPoint>& origin,
                 const std::vector<Eigen::Vector3d>& world, unsigned seed) {
  Model m = testing::MakeRandomModel(5, 1, seed);
  m.geo_origin = origin;
  m.world_from_model = Sim3d();
  m.frames.clear();
  for (std::size_t i = 0; i < world.size(); ++i) {
    m.frames.push_back(
        ModelFrame{static_cast<int>(i), 0.1 * i,
                   Rigid3d(Eigen::Quaterniond::Identity(), -world[i])});
  }
  return m;
}

std::string LatLon(const GeoPoint& g) {
  std::ostringstream s;
  s.precision(10);
  s << g.lat << "," << g.lon;
  return s.str();
}

const GeoPoint kOrigin{41.8708, -87.6505, 181.0};

class VlCatalogueTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vl_catalogue_tool_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::vector<Eigen::Vector3d> west, east;
    for (int x = 0; x <= 60; ++x) {
      west.emplace_back(x, 0.0, 1.5);
      east.emplace_back(500.0 + x, 0.0, 1.5);
    }
    SaveModel(dir_ / "west.vlm", ModelAlong(kOrigin, west, 1));
    SaveModel(dir_ / "east.vlm", ModelAlong(kOrigin, east, 2));
    SaveModel(dir_ / "unaligned.vlm", ModelAlong(std::nullopt, west, 3));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const std::string& name) const {
    return (dir_ / name).string();
  }
  GeoPoint At(double east, double north) const {
    return EnuFrame(kOrigin).ToGeo(Eigen::Vector3d(east, north, 0.0));
  }

  fs::path dir_;
};

TEST_F(VlCatalogueTool, AddsListsFindsAndRemoves) {
  const ProcessResult add = Catalogue(
      {"add", P("cat"), P("west.vlm"), P("east.vlm"), P("unaligned.vlm")});
  ASSERT_TRUE(add.ok()) << add.stderr_text;
  EXPECT_NE(add.stdout_text.find("west\t"), std::string::npos);
  ASSERT_TRUE(
      Catalogue({"add", P("cat"), P("west.vlm"), "--name", "west2"}).ok());
  const ProcessResult list = Catalogue({"list", P("cat")});
  ASSERT_TRUE(list.ok());
  for (const char* name : {"west\t", "west2\t", "east\t", "unaligned\t"})
    EXPECT_NE(list.stdout_text.find(name), std::string::npos) << name;
  EXPECT_NE(list.stdout_text.find("unaligned\tno coverage area"),
            std::string::npos)
      << list.stdout_text;

  const ProcessResult near =
      Catalogue({"find", P("cat"), "--near", LatLon(At(530.0, 10.0))});
  ASSERT_TRUE(near.ok()) << near.stderr_text;
  EXPECT_EQ(near.stdout_text.rfind("10.0 m\teast\t", 0), 0u)
      << near.stdout_text;
  const ProcessResult wide =
      Catalogue({"find", P("cat"), "--near", LatLon(At(30.0, 5.0)) + ",1000"});
  ASSERT_TRUE(wide.ok());
  EXPECT_EQ(std::count(wide.stdout_text.begin(), wide.stdout_text.end(), '\n'),
            3);  // west, west2 at 5 m; east at 470 m.
  EXPECT_NE(wide.stdout_text.find("470.0 m\teast"), std::string::npos);
  const ProcessResult none =
      Catalogue({"find", P("cat"), "--near", LatLon(At(290.0, 0.0))});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.stderr_text.find("the nearest, 'east', is 210 m away"),
            std::string::npos)
      << none.stderr_text;
  const ProcessResult by_name =
      Catalogue({"find", P("cat"), "--name", "unaligned"});
  ASSERT_TRUE(by_name.ok());
  EXPECT_NE(by_name.stdout_text.find("unaligned.vlm"), std::string::npos);

  ASSERT_TRUE(Catalogue({"remove", P("cat"), "west2"}).ok());
  EXPECT_FALSE(fs::exists(dir_ / "cat" / "west2.vlm"));
  EXPECT_EQ(Catalogue({"remove", P("cat"), "west2"}).exit_code, 1);
  EXPECT_EQ(Catalogue({"find", P("cat"), "--name", "west2"}).exit_code, 1);
}

TEST_F(VlCatalogueTool, UsageErrorsExitTwoAndBadInputOne) {
  EXPECT_EQ(Catalogue({}).exit_code, 2);
  EXPECT_EQ(Catalogue({"add", P("cat")}).exit_code, 2);
  EXPECT_EQ(Catalogue({"add", P("cat"), P("west.vlm"), P("east.vlm"), "--name",
                       "both"})
                .exit_code,
            2);
  EXPECT_EQ(Catalogue({"find", P("cat")}).exit_code, 2);
  ASSERT_TRUE(Catalogue({"add", P("cat"), P("west.vlm")}).ok());
  EXPECT_EQ(Catalogue({"find", P("cat"), "--near", "41.8"}).exit_code, 2);
  EXPECT_EQ(Catalogue({"find", P("cat"), "--near", "41.8,x"}).exit_code, 2);
  EXPECT_EQ(Catalogue({"find", P("cat"), "--near", "141.8,2"}).exit_code, 1);
  EXPECT_EQ(Catalogue({"find", P("cat"), "--near", "41.8,2", "--name", "w"})
                .exit_code,
            2);
  const ProcessResult missing = Catalogue({"list", P("nowhere")});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.stderr_text.find(P("nowhere")), std::string::npos);
  WriteFileAtomic(dir_ / "junk.vlm", "not a model");
  const ProcessResult junk = Catalogue({"add", P("cat"), P("junk.vlm")});
  EXPECT_EQ(junk.exit_code, 1);
  EXPECT_NE(junk.stderr_text.find(P("junk.vlm")), std::string::npos);
}

// A corrupt index: every command fails with one line naming it, and the
// index and the models are left as they were.
TEST_F(VlCatalogueTool, CorruptIndexIsOneLineAndNothingIsLost) {
  ASSERT_TRUE(Catalogue({"add", P("cat"), P("west.vlm")}).ok());
  const fs::path index = dir_ / "cat" / "catalogue.csv";
  const std::string good = ReadFile(index);
  const std::string corrupt = good.substr(0, good.size() / 2);
  WriteFileAtomic(index, corrupt);
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{
           {"list", P("cat")},
           {"add", P("cat"), P("east.vlm")},
           {"remove", P("cat"), "west"},
           {"find", P("cat"), "--name", "west"}}) {
    const ProcessResult r = Catalogue(args);
    EXPECT_EQ(r.exit_code, 1) << args[0];
    EXPECT_EQ(r.stderr_text.rfind("vl-catalogue: error: " + index.string(), 0),
              0u)
        << r.stderr_text;
    EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1)
        << r.stderr_text;
  }
  EXPECT_EQ(ReadFile(index), corrupt);
  EXPECT_TRUE(fs::exists(dir_ / "cat" / "west.vlm"));
  EXPECT_FALSE(fs::exists(dir_ / "cat" / "east.vlm"));
}

// Two vl-catalogue processes adding 10 models each at the same time.
TEST_F(VlCatalogueTool, TwoWritersAtOnceLoseNothing) {
  std::vector<pid_t> writers;
  for (const std::string writer : {"a", "b"}) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int i = 0; i < 10; ++i) {
        const ProcessResult r =
            Catalogue({"add", P("cat"), P("west.vlm"), "--name",
                       writer + std::to_string(i)});
        if (!r.ok()) ::_exit(1);
      }
      ::_exit(0);
    }
    writers.push_back(pid);
  }
  for (const pid_t pid : writers) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const ProcessResult list = Catalogue({"list", P("cat")});
  ASSERT_TRUE(list.ok());
  EXPECT_EQ(std::count(list.stdout_text.begin(), list.stdout_text.end(), '\n'),
            20)
      << list.stdout_text;
}

// The model a survey's ground truth implies: what vl-build --align survey-gt
// maps, up to its millimetres of error (every 10th frame, as the builder
// samples), about `origin` with its world turned into local ENU by
// `enu_from_world`.
Model ModelFromSurvey(
    const DatasetManifest& manifest, const GeoPoint& origin,
    const Eigen::Matrix3d& enu_from_world = Eigen::Matrix3d::Identity()) {
  const Trajectory survey = ReadTum(manifest.survey.ground_truth);
  std::vector<Eigen::Vector3d> centres;
  for (std::size_t i = 0; i < survey.size(); i += 10)
    centres.push_back(enu_from_world * survey[i].world_from_cam.translation);
  return ModelAlong(origin, centres, 4);
}

// The first ground-truth position of the dataset's first query, WGS84 (as
// ModelFromSurvey places the world).
GeoPoint QueryStart(
    const DatasetManifest& manifest, const GeoPoint& origin,
    const Eigen::Matrix3d& enu_from_world = Eigen::Matrix3d::Identity()) {
  const Trajectory query = ReadTum(manifest.queries.at(0).ground_truth);
  return EnuFrame(origin).ToGeo(enu_from_world *
                                query.front().world_from_cam.translation);
}

// The street and the cafe (vl-synth, quick) and KITTI 07 (vl-data import):
// each query's start picks its own dataset's model, and only that one.
// KITTI's odometry poses come without GPS (its import has no geo origin), so
// the test places the drive itself: its first camera 1.5 km north of the
// street's origin (the cafe is 2.2 km from the street), its camera frame
// (x right, y down, z forward) turned into east, north, up.
TEST_F(VlCatalogueTool, ChoosesStreetCafeOrKittiFromTheQueryPosition) {
  std::vector<std::string> add = {"add", P("cat")};
  std::vector<std::pair<std::string, GeoPoint>> queries;  // Expected, where.
  for (const std::string world : {"street", "cafe"}) {
    const ProcessResult synth = RunTool(
        "vl-synth",
        {"--world", world, "--quick", "--out", P(world), "--seed", "2"});
    ASSERT_TRUE(synth.ok()) << synth.stderr_text;
    const DatasetManifest manifest =
        ReadDatasetManifest(dir_ / world / "dataset.yaml");
    ASSERT_TRUE(manifest.geo_origin.has_value()) << world;
    SaveModel(dir_ / (world + ".vlm"),
              ModelFromSurvey(manifest, *manifest.geo_origin));
    add.push_back(P(world + ".vlm"));
    queries.emplace_back(world, QueryStart(manifest, *manifest.geo_origin));
  }
  const fs::path kitti = DataDir() / "kitti";
  const bool have_kitti = fs::exists(kitti / "sequences" / "07");
  if (have_kitti) {
    const ProcessResult import = RunTool(
        "vl-data",
        {"import", "kitti", kitti.string(), "07", "--out", P("kitti-07")});
    ASSERT_TRUE(import.ok()) << import.stderr_text;
    const DatasetManifest manifest =
        ReadDatasetManifest(dir_ / "kitti-07" / "dataset.yaml");
    EXPECT_FALSE(manifest.geo_origin.has_value());
    const GeoPoint origin = EnuFrame(kOrigin).ToGeo({0.0, 1500.0, 0.0});
    Eigen::Matrix3d enu_from_kitti;
    enu_from_kitti << 1, 0, 0,  //
        0, 0, 1,                //
        0, -1, 0;
    SaveModel(dir_ / "kitti-07.vlm",
              ModelFromSurvey(manifest, origin, enu_from_kitti));
    add.push_back(P("kitti-07.vlm"));
    queries.emplace_back("kitti-07",
                         QueryStart(manifest, origin, enu_from_kitti));
  }
  ASSERT_TRUE(Catalogue(add).ok());
  for (const auto& [expected, where] : queries) {
    const ProcessResult found =
        Catalogue({"find", P("cat"), "--near", LatLon(where)});
    ASSERT_TRUE(found.ok()) << expected << ": " << found.stderr_text;
    EXPECT_EQ(
        std::count(found.stdout_text.begin(), found.stdout_text.end(), '\n'), 1)
        << expected << ": " << found.stdout_text;
    EXPECT_NE(found.stdout_text.find(" m\t" + expected + "\t"),
              std::string::npos)
        << expected << ": " << found.stdout_text;
  }
  if (!have_kitti) {
    GTEST_SKIP() << "KITTI data not found under " << DataDir()
                 << ": street and cafe chosen; KITTI 07 not tried";
  }
}

}  // namespace
}  // namespace vl
