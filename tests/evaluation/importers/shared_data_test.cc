// Imports of the real data in ../shared/datasets (or $VL_DATA_DIR); skipped,
// saying so, when it is absent.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "evaluation/importers/importers.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/tum.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

fs::path DataDir() {
  const char* env = std::getenv("VL_DATA_DIR");
  return env != nullptr
             ? fs::path(env)
             : vl::testing_util::SourceDir() / ".." / "shared" / "datasets";
}

TEST(SharedData, KittiSequence07) {
  const fs::path root = DataDir() / "kitti";
  if (!fs::exists(root / "sequences" / "07")) {
    GTEST_SKIP() << "no KITTI data at " << root << " (set VL_DATA_DIR)";
  }
  const fs::path out = testing_util::TempDir("vl_shared") / "kitti";
  const ImportResult result = ImportKitti(root, "07", out, {});
  const DatasetManifest m = ReadDatasetManifest(result.manifest);
  const Camera camera = ReadCameraYaml(m.camera);
  EXPECT_EQ(camera.width, 1226);
  EXPECT_EQ(camera.height, 370);
  EXPECT_NEAR(camera.fx, 707.0912, 1e-9);
  EXPECT_NEAR(camera.cy, 183.1104, 1e-9);
  const Trajectory survey = ReadTum(m.survey.ground_truth);
  const Trajectory query = ReadTum(m.Query("query").ground_truth);
  EXPECT_EQ(survey.size() + query.size(), 160u);
  EXPECT_EQ(survey.size(), 80u);
  // World = camera at frame 0.
  EXPECT_LT(survey[0].world_from_cam.translation.norm(), 1e-6);
  EXPECT_NEAR(survey[0].t, 0.0, 1e-9);
  // Frame 159 (the last query frame) keeps the last line of poses/07.txt.
  std::ifstream poses(root / "poses" / "07.txt");
  std::string line, last;
  while (std::getline(poses, line)) last = line;
  std::istringstream fields(last);
  double v[12];
  for (double& x : v) fields >> x;
  EXPECT_NEAR(query.back().t, 16.53376, 1e-6);  // Last line of times.txt.
  EXPECT_LT((query.back().world_from_cam.translation -
             Eigen::Vector3d(v[3], v[7], v[11]))
                .norm(),
            1e-6);
  Eigen::Matrix3d r;
  r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  EXPECT_LT(RotationAngle(query.back().world_from_cam.rotation,
                          Eigen::Quaterniond(r)),
            1e-5);
  FrameSourceOptions fo;
  fo.times = m.survey.times;
  auto source = OpenFrameSource(m.survey.video.string(), fo);
  EXPECT_EQ(source->frame_count(), 80);
  EXPECT_EQ(source->width(), 1226);
}

TEST(SharedData, StrechaFountainDownscaled) {
  const fs::path root = DataDir() / "strecha" / "fountain-P11";
  if (!fs::exists(root / "gt_dense_cameras")) {
    GTEST_SKIP() << "no Strecha data at " << root << " (set VL_DATA_DIR)";
  }
  const fs::path out = testing_util::TempDir("vl_shared") / "fountain";
  ImportOptions options;
  options.max_size = 768;
  const ImportResult result = ImportStrecha(root, out, options);
  const DatasetManifest m = ReadDatasetManifest(result.manifest);
  const Camera camera = ReadCameraYaml(m.camera);
  EXPECT_EQ(camera.width, 768);
  EXPECT_EQ(camera.height, 512);
  EXPECT_NEAR(camera.fx, 2759.48 / 4, 1e-9);
  const Trajectory gt = ReadTum(m.survey.ground_truth);
  ASSERT_EQ(gt.size(), 11u);
  // 0000.jpg.camera: C = (-7.28137, -7.57667, 0.204446).
  EXPECT_LT((gt[0].world_from_cam.translation -
             Eigen::Vector3d(-7.28137, -7.57667, 0.204446))
                .norm(),
            1e-9);
  FrameSourceOptions fo;
  fo.times = m.survey.times;
  auto source = OpenFrameSource(m.survey.video.string(), fo);
  EXPECT_EQ(source->frame_count(), 11);
  EXPECT_EQ(source->width(), 768);
}

}  // namespace
}  // namespace vl
