#include "localizer/sfm/colmap_commands.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/sfm/colmap_model.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  return testing_util::TempDir("vl_colmap_commands_" + name);
}

// The value after `flag`, "<absent>" if the flag is not there.
std::string Value(const std::vector<std::string>& args,
                  const std::string& flag) {
  const auto it = std::find(args.begin(), args.end(), flag);
  return it == args.end() || it + 1 == args.end() ? "<absent>" : *(it + 1);
}

TEST(ColmapCommands, FeatureExtractorFixesTheCamera) {
  ColmapFeatureExtractorOptions o;
  o.database_path = "db.db";
  o.image_path = "images";
  o.camera.model_name = "PINHOLE";
  o.camera.params = {500, 500, 320, 240};
  o.num_threads = 2;
  std::vector<std::string> args = ColmapFeatureExtractorArgs(o);
  EXPECT_EQ(args[0], "feature_extractor");
  EXPECT_EQ(args.size() % 2, 1u);
  EXPECT_EQ(Value(args, "--database_path"), "db.db");
  EXPECT_EQ(Value(args, "--image_path"), "images");
  EXPECT_EQ(Value(args, "--image_list_path"), "<absent>");
  EXPECT_EQ(Value(args, "--ImageReader.single_camera"), "1");
  EXPECT_EQ(Value(args, "--ImageReader.camera_model"), "PINHOLE");
  EXPECT_EQ(Value(args, "--ImageReader.camera_params"),
            o.camera.ParamsString());
  EXPECT_EQ(Value(args, "--SiftExtraction.use_gpu"), "0");
  EXPECT_EQ(Value(args, "--SiftExtraction.num_threads"), "2");
  EXPECT_EQ(Value(args, "--SiftExtraction.max_num_features"), "<absent>");
  o.image_list_path = "list.txt";
  o.max_num_features = 4096;
  args = ColmapFeatureExtractorArgs(o);
  EXPECT_EQ(Value(args, "--image_list_path"), "list.txt");
  EXPECT_EQ(Value(args, "--SiftExtraction.max_num_features"), "4096");
}

TEST(ColmapCommands, MatchersPassOnlyWhatIsSet) {
  ColmapSequentialMatcherOptions o;
  o.database_path = "db.db";
  o.num_threads = 3;
  std::vector<std::string> args = ColmapSequentialMatcherArgs(o);
  EXPECT_EQ(args[0], "sequential_matcher");
  EXPECT_EQ(Value(args, "--SiftMatching.num_threads"), "3");
  EXPECT_EQ(Value(args, "--SiftMatching.use_gpu"), "0");
  EXPECT_EQ(Value(args, "--SequentialMatching.overlap"), "<absent>");
  EXPECT_EQ(Value(args, "--SequentialMatching.quadratic_overlap"), "<absent>");
  o.num_threads = -1;
  o.overlap = 5;
  o.quadratic_overlap = false;
  args = ColmapSequentialMatcherArgs(o);
  EXPECT_EQ(Value(args, "--SequentialMatching.overlap"), "5");
  EXPECT_EQ(Value(args, "--SequentialMatching.quadratic_overlap"), "0");
  EXPECT_EQ(Value(args, "--SiftMatching.num_threads"), "-1");
  args = ColmapExhaustiveMatcherArgs({"db.db", 2});
  EXPECT_EQ(args[0], "exhaustive_matcher");
  EXPECT_EQ(Value(args, "--SiftMatching.num_threads"), "2");
  args = ColmapMatchesImporterArgs({"db.db", "pairs.txt", 2});
  EXPECT_EQ(args[0], "matches_importer");
  EXPECT_EQ(Value(args, "--match_list_path"), "pairs.txt");
  EXPECT_EQ(Value(args, "--match_type"), "pairs");
}

TEST(ColmapCommands, MapperAndRegistratorKeepTheIntrinsicsFixed) {
  ColmapMapperCommand c;
  c.database_path = "db.db";
  c.image_path = "images";
  c.output_path = "sparse";
  c.num_threads = 2;
  std::vector<std::string> args = ColmapMapperArgs(c);
  EXPECT_EQ(args[0], "mapper");
  EXPECT_EQ(Value(args, "--output_path"), "sparse");
  EXPECT_EQ(Value(args, "--Mapper.num_threads"), "2");
  EXPECT_EQ(Value(args, "--random_seed"), "<absent>");
  EXPECT_EQ(Value(args, "--Mapper.init_min_tri_angle"), "<absent>");
  for (const auto& a : {ColmapMapperArgs(ColmapMapperCommand()),
                        ColmapImageRegistratorArgs({"db", "in", "out", 1})}) {
    EXPECT_EQ(Value(a, "--Mapper.ba_refine_focal_length"), "0");
    EXPECT_EQ(Value(a, "--Mapper.ba_refine_principal_point"), "0");
    EXPECT_EQ(Value(a, "--Mapper.ba_refine_extra_params"), "0");
  }
  c.refine_intrinsics = true;
  args = ColmapMapperArgs(c);
  EXPECT_EQ(Value(args, "--Mapper.ba_refine_focal_length"), "1");
  EXPECT_EQ(Value(args, "--Mapper.ba_refine_principal_point"), "0");
  EXPECT_EQ(Value(args, "--Mapper.ba_refine_extra_params"), "1");
  c.refine_intrinsics = false;
  c.random_seed = 1u;
  c.extract_colors = false;
  c.init_min_tri_angle = 8.0;
  c.init_image_id1 = 3;
  c.init_image_id2 = 7;
  args = ColmapMapperArgs(c);
  EXPECT_EQ(Value(args, "--random_seed"), "1");
  EXPECT_EQ(Value(args, "--Mapper.extract_colors"), "0");
  EXPECT_DOUBLE_EQ(std::stod(Value(args, "--Mapper.init_min_tri_angle")), 8.0);
  EXPECT_EQ(Value(args, "--Mapper.init_image_id1"), "3");
  EXPECT_EQ(Value(args, "--Mapper.init_image_id2"), "7");
  args = ColmapImageRegistratorArgs({"db", "in", "out", 1});
  EXPECT_EQ(args[0], "image_registrator");
  EXPECT_EQ(Value(args, "--input_path"), "in");
  args = ColmapModelToTextArgs("sparse/0", "txt/0");
  EXPECT_EQ(args, (std::vector<std::string>{"model_converter", "--input_path",
                                            "sparse/0", "--output_path",
                                            "txt/0", "--output_type", "TXT"}));
}

TEST(ColmapCommands, RunFailuresAreStatuses) {
  const fs::path dir = TempDir("run");
  ColmapRunResult r =
      RunColmap("/nonexistent/colmap", {"mapper"}, dir / "log.txt");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/colmap"), std::string::npos) << r.error;
  // A stand-in that fails after writing to its log.
  const fs::path fake = dir / "colmap";
  std::ofstream(fake) << "#!/bin/sh\necho \"$QT_QPA_PLATFORM $1\"\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  r = RunColmap(fake.string(), {"mapper"}, dir / "log.txt");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("colmap mapper failed (exit 3)"), std::string::npos)
      << r.error;
  EXPECT_EQ(r.log_tail, "offscreen mapper");
  r = RunColmap(fake.string(), {"again"}, dir / "log.txt", true);
  EXPECT_EQ(r.log_tail, "offscreen mapper | offscreen again");
  fs::remove_all(dir);
}

TEST(ColmapModel, ReadsColmapImagesAsWorldFromCam) {
  const fs::path dir = TempDir("images");
  // cam_from_world: rotation 90 degrees about z, translation (1, 2, 3).
  const double h = std::sqrt(0.5);
  std::ofstream(dir / "images.txt")
      << "# Image list with two lines of data per image:\n"
         "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
         "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
         "1 "
      << std::to_string(h) << " 0 0 " << std::to_string(h)
      << " 1 2 3 1 survey/000000.png\n"
         "10.5 20.5 -1 11.0 3.0 7\n"
         "2 1 0 0 0 0 0 0 1 query-query/000001.png\n"
         "\n";
  const auto images = ReadColmapImagesTxt(dir / "images.txt");
  ASSERT_EQ(images.size(), 2u);
  const Rigid3d& a = images.at("survey/000000.png");
  // Centre = -R^T t: R^T (1, 2, 3) = (2, -1, 3).
  EXPECT_NEAR(a.translation.x(), -2.0, 1e-5);
  EXPECT_NEAR(a.translation.y(), 1.0, 1e-5);
  EXPECT_NEAR(a.translation.z(), -3.0, 1e-5);
  EXPECT_NEAR(images.at("query-query/000001.png").translation.norm(), 0.0,
              1e-12);
  std::ofstream(dir / "bad.txt") << "1 0.5 0 0\n";
  EXPECT_THROW(ReadColmapImagesTxt(dir / "bad.txt"), FileError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
