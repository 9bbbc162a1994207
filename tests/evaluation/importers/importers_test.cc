#include "evaluation/importers/importers.h"

#include <cstdio>
#include <fstream>
#include <iomanip>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "localizer/base/error.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/tum.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

// A known world_from_cam pose per frame.
Rigid3d PoseOf(int i) {
  return Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                     0.1 * i + 0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
                 Eigen::Vector3d(1.5 * i, -0.25 * i, 3.0 + i));
}

void WriteImage(const fs::path& file, int width, int height, int level) {
  fs::create_directories(file.parent_path());
  ASSERT_TRUE(cv::imwrite(file.string(),
                          cv::Mat(height, width, CV_8UC1, cv::Scalar(level))));
}

std::string Name(const char* format, int i) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, i);
  return buffer;
}

void ExpectSamePose(const Rigid3d& a, const Rigid3d& b) {
  EXPECT_LT((a.translation - b.translation).norm(), 1e-6);
  EXPECT_LT(RotationAngle(a.rotation, b.rotation), 1e-6);
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// KITTI odometry layout with `n` frames of sequence 00.
fs::path MakeKitti(const fs::path& dir, int n) {
  const fs::path seq = dir / "sequences" / "00";
  std::ofstream(dir / "calib_unused.txt");
  fs::create_directories(seq);
  fs::create_directories(dir / "poses");
  std::ofstream(seq / "calib.txt")
      << "P0: 7.0e+02 0 6.0e+01 0 0 7.1e+02 2.0e+01 0 0 0 1 0\n"
      << "P1: 7.0e+02 0 6.0e+01 -3.8e+02 0 7.1e+02 2.0e+01 0 0 0 1 0\n";
  std::ofstream times(seq / "times.txt");
  std::ofstream poses(dir / "poses" / "00.txt");
  for (int i = 0; i < n; ++i) {
    WriteImage(seq / "image_0" / Name("%06d.png", i), 122, 37, 10 * i);
    times << 0.1 * i << "\n";
    const Eigen::Matrix<double, 3, 4> m = PoseOf(i).Matrix3x4();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c)
        poses << (r + c ? " " : "") << std::setprecision(12) << m(r, c);
    }
    poses << "\n";
  }
  return dir;
}

TEST(Importers, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(ImportOptions().Check());
  ImportOptions options;
  options.survey = FrameRange{0, 2};
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(Importers, ParseFrameRange) {
  const FrameRange r = ParseFrameRange("3:10");
  EXPECT_EQ(r.first, 3);
  EXPECT_EQ(r.end, 10);
  EXPECT_THROW(ParseFrameRange("10:3"), UsageError);
  EXPECT_THROW(ParseFrameRange("3-10"), UsageError);
  EXPECT_THROW(ParseFrameRange("3:10x"), UsageError);
  EXPECT_THROW(ParseFrameRange("-1:2"), UsageError);
}

TEST(Kitti, EvenOddSplitKeepsPosesAndTimes) {
  const fs::path dir = testing_util::TempDir("vl_import");
  const fs::path root = MakeKitti(dir / "kitti", 6);
  const ImportResult result = ImportKitti(root, "00", dir / "out", {});
  ASSERT_EQ(result.sequences.size(), 2u);
  EXPECT_EQ(result.sequences[0].frames, 3);
  EXPECT_EQ(result.sequences[1].frames_with_ground_truth, 3);
  EXPECT_TRUE(result.notes.empty());

  const DatasetManifest m = ReadDatasetManifest(result.manifest);
  EXPECT_EQ(m.name, "kitti-00");
  const Camera camera = ReadCameraYaml(m.camera);
  EXPECT_EQ(camera.model, Camera::Model::kPinhole);
  EXPECT_EQ(camera.width, 122);
  EXPECT_EQ(camera.height, 37);
  EXPECT_DOUBLE_EQ(camera.fx, 700.0);
  EXPECT_DOUBLE_EQ(camera.fy, 710.0);
  EXPECT_DOUBLE_EQ(camera.cx, 60.0);
  EXPECT_DOUBLE_EQ(camera.cy, 20.0);

  const Sequence& query = m.Query("query");
  EXPECT_EQ(query.kind, "continuous");
  const Trajectory gt = ReadTum(query.ground_truth);
  ASSERT_EQ(gt.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(gt[k].t, 0.1 * (2 * k + 1), 1e-9);
    ExpectSamePose(gt[k].world_from_cam, PoseOf(2 * k + 1));
  }
  // The query's images are the odd frames, with the same times.
  FrameSourceOptions fo;
  fo.times = query.times;
  auto source = OpenFrameSource(query.video.string(), fo);
  ASSERT_EQ(source->frame_count(), 3);
  source->Seek(2);
  const auto frame = source->Next();
  EXPECT_NEAR(frame->timestamp, 0.5, 1e-9);
  EXPECT_EQ(frame->image.data()[0], 50);
  EXPECT_TRUE(fs::is_symlink(query.video / "000002.png"));

  // A second import needs --force.
  EXPECT_NE(ErrorOf([&] {
              ImportKitti(root, "00", dir / "out", {});
            }).find("--force"),
            std::string::npos);
  ImportOptions force;
  force.force = true;
  EXPECT_NO_THROW(ImportKitti(root, "00", dir / "out", force));
}

TEST(Kitti, FrameRangesAndCopies) {
  const fs::path dir = testing_util::TempDir("vl_import");
  const fs::path root = MakeKitti(dir / "kitti", 8);
  ImportOptions options;
  options.survey = FrameRange{0, 5};
  options.query = FrameRange{5, 8};
  options.copy = true;
  const ImportResult result = ImportKitti(root, "00", dir / "out", options);
  const DatasetManifest m = ReadDatasetManifest(result.manifest);
  const Trajectory survey = ReadTum(m.survey.ground_truth);
  ASSERT_EQ(survey.size(), 5u);
  ExpectSamePose(survey[4].world_from_cam, PoseOf(4));
  const Trajectory query = ReadTum(m.Query("query").ground_truth);
  ASSERT_EQ(query.size(), 3u);
  ExpectSamePose(query[0].world_from_cam, PoseOf(5));
  EXPECT_FALSE(fs::is_symlink(m.survey.video / "000000.png"));

  options.query = FrameRange{5, 9};
  options.force = true;
  EXPECT_THROW(ImportKitti(root, "00", dir / "out", options), UsageError);
}

TEST(Kitti, RefusesInputsThatDoNotLineUp) {
  const fs::path dir = testing_util::TempDir("vl_import");
  const fs::path root = MakeKitti(dir / "kitti", 4);
  const fs::path seq = root / "sequences" / "00";
  ImportOptions options;
  options.force = true;
  auto error = [&] {
    return ErrorOf([&] { ImportKitti(root, "00", dir / "out", options); });
  };

  std::ofstream(seq / "times.txt", std::ios::app) << "0.4\n";
  std::string e = error();
  EXPECT_NE(e.find("4 images in image_0, 5 times"), std::string::npos) << e;

  std::ofstream(seq / "times.txt") << "0\n0.1\n0.1\n0.3\n";
  e = error();
  EXPECT_NE(e.find("times.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("do not increase"), std::string::npos) << e;

  std::ofstream(seq / "times.txt") << "0\n0.1\n0.2\n0.3\n";
  std::ofstream(root / "poses" / "00.txt", std::ios::app)
      << "1 0 0 0 0 1 0 0 0 0 2 0\n";
  e = error();
  EXPECT_NE(e.find("line 5: not a rotation"), std::string::npos) << e;

  std::ofstream(seq / "calib.txt") << "P1: 1 2 3\n";
  e = error();
  EXPECT_NE(e.find("no P0"), std::string::npos) << e;

  e = ErrorOf([&] { ImportKitti(root, "01", dir / "out", options); });
  EXPECT_NE(e.find("01"), std::string::npos) << e;
}

// A Strecha set of `n` 60x40 images; camera i at pose PoseOf(i).
fs::path MakeStrecha(const fs::path& dir, int n) {
  fs::create_directories(dir / "images");
  fs::create_directories(dir / "gt_dense_cameras");
  std::ofstream(dir / "images" / "K.txt") << "50 0 29.5\n0 52 19.5\n0 0 1";
  for (int i = 0; i < n; ++i) {
    const std::string name = Name("%04d.jpg", i);
    WriteImage(dir / "images" / name, 60, 40, 200);
    const Eigen::Matrix3d r = PoseOf(i).RotationMatrix();
    const Eigen::Vector3d c = PoseOf(i).translation;
    std::ofstream camera(dir / "gt_dense_cameras" / (name + ".camera"));
    camera << std::setprecision(15) << "50 0 29.5\n0 52 19.5\n0 0 1\n0 0 0\n";
    for (int row = 0; row < 3; ++row) {
      camera << r(row, 0) << " " << r(row, 1) << " " << r(row, 2) << "\n";
    }
    camera << c.x() << " " << c.y() << " " << c.z() << "\n60 40\n";
  }
  return dir;
}

TEST(Strecha, DownscalesAndKeepsPoses) {
  const fs::path dir = testing_util::TempDir("vl_import");
  const fs::path root = MakeStrecha(dir / "fountain-P3", 3);
  ImportOptions options;
  options.max_size = 30;
  const ImportResult result = ImportStrecha(root, dir / "out", options);
  const DatasetManifest m = ReadDatasetManifest(result.manifest);
  EXPECT_EQ(m.name, "strecha-fountain-P3");
  EXPECT_EQ(m.survey.kind, "intermittent");
  EXPECT_TRUE(m.queries.empty());
  const Camera camera = ReadCameraYaml(m.camera);
  EXPECT_EQ(camera.width, 30);
  EXPECT_EQ(camera.height, 20);
  EXPECT_DOUBLE_EQ(camera.fx, 25.0);
  EXPECT_DOUBLE_EQ(camera.cx, 14.5);  // (29.5 + 0.5) / 2 - 0.5.
  const cv::Mat small = cv::imread((m.survey.video / "000001.jpg").string());
  EXPECT_EQ(small.cols, 30);
  EXPECT_EQ(small.rows, 20);
  const Trajectory gt = ReadTum(m.survey.ground_truth);
  ASSERT_EQ(gt.size(), 3u);
  for (int i = 0; i < 3; ++i) ExpectSamePose(gt[i].world_from_cam, PoseOf(i));

  // 40 * 25 / 60 = 16.7 rows round to 17: the vertical factor is 17 / 40.
  options.max_size = 25;
  options.force = true;
  ImportStrecha(root, dir / "out", options);
  const Camera odd = ReadCameraYaml(dir / "out" / "camera.yaml");
  EXPECT_EQ(odd.width, 25);
  EXPECT_EQ(odd.height, 17);
  EXPECT_NEAR(odd.fx, 50.0 * 25 / 60, 1e-12);
  EXPECT_NEAR(odd.fy, 52.0 * 17 / 40, 1e-12);
  EXPECT_NEAR(odd.cy, 20.0 * 17 / 40 - 0.5, 1e-12);
  EXPECT_EQ(cv::imread((dir / "out" / "survey" / "000000.jpg").string()).rows,
            17);

  // Without --max-size the images are linked as they are.
  options.max_size = 0;
  options.force = true;
  ImportStrecha(root, dir / "out", options);
  EXPECT_EQ(ReadCameraYaml(dir / "out" / "camera.yaml").width, 60);
  EXPECT_TRUE(fs::is_symlink(dir / "out" / "survey" / "000000.jpg"));
}

TEST(Strecha, RefusesInconsistentSets) {
  const fs::path dir = testing_util::TempDir("vl_import");
  const fs::path root = MakeStrecha(dir / "set", 3);
  ImportOptions options;
  options.force = true;
  auto error = [&] {
    return ErrorOf([&] { ImportStrecha(root, dir / "out", options); });
  };

  WriteImage(root / "images" / "0003.jpg", 60, 40, 1);
  std::string e = error();
  EXPECT_NE(e.find("3 camera files for 4 images"), std::string::npos) << e;
  fs::remove(root / "images" / "0003.jpg");

  WriteImage(root / "images" / "0002.jpg", 64, 40, 1);
  e = error();
  EXPECT_NE(e.find("0002.jpg: is 64x40"), std::string::npos) << e;
  WriteImage(root / "images" / "0002.jpg", 60, 40, 1);

  std::ofstream(root / "gt_dense_cameras" / "0001.jpg.camera") << "1 2 3\n";
  e = error();
  EXPECT_NE(e.find("0001.jpg.camera"), std::string::npos) << e;
  EXPECT_NE(e.find("26 values"), std::string::npos) << e;
}

// A TUM RGB-D sequence: images at 30 Hz from t = 1000, ground truth at 100 Hz
// covering frames 0..n-2 (the last frame has none within 4 ms).
fs::path MakeTum(const fs::path& dir, int n) {
  std::ofstream rgb(dir / "rgb.txt");
  std::ofstream gt(dir / "groundtruth.txt");
  fs::create_directories(dir / "rgb");
  rgb << "# color images\n# file: 'x.bag'\n# timestamp filename\n";
  gt << "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
  for (int i = 0; i < n; ++i) {
    const double t = 1000.0 + i / 30.0;
    const std::string name = "rgb/" + Name("%d.png", 1000000 + i);
    WriteImage(dir / name, 64, 48, 5 * i);
    rgb << std::fixed << std::setprecision(6) << t << " " << name << "\n";
  }
  for (int k = 0; k / 100.0 <= (n - 2) / 30.0 + 0.01; ++k) {
    // Samples on the image times carry the image's pose.
    const double t = 1000.0 + k / 100.0;
    const int frame = static_cast<int>(std::lround(t * 30.0 - 30000.0));
    const Rigid3d p = std::abs((1000.0 + frame / 30.0) - t) < 0.004
                          ? PoseOf(frame)
                          : PoseOf(99);
    gt << std::fixed << std::setprecision(9) << t << " " << p.translation.x()
       << " " << p.translation.y() << " " << p.translation.z() << " "
       << p.rotation.x() << " " << p.rotation.y() << " " << p.rotation.z()
       << " " << p.rotation.w() << "\n";
  }
  return dir;
}

TEST(TumRgbd, AssociatesAndReportsFramesWithoutGroundTruth) {
  const fs::path dir = testing_util::TempDir("vl_import");
  fs::create_directories(dir / "rgbd_dataset_freiburg1_xyz");
  const fs::path root = MakeTum(dir / "rgbd_dataset_freiburg1_xyz", 7);
  ImportOptions options;
  options.association_tolerance_s = 0.004;
  options.survey = FrameRange{0, 4};
  options.query = FrameRange{4, 7};
  // Known freiburg1 intrinsics expect 640x480; give ours instead.
  Camera camera = Camera::Pinhole(64, 48, 52, 52, 31.5, 23.5);
  WriteCameraYaml(dir / "cam.yaml", camera);
  options.camera = dir / "cam.yaml";
  const ImportResult result = ImportTumRgbd(root, dir / "out", options);
  ASSERT_EQ(result.sequences.size(), 2u);
  EXPECT_EQ(result.sequences[1].frames, 3);
  EXPECT_EQ(result.sequences[1].frames_with_ground_truth, 2);
  ASSERT_EQ(result.notes.size(), 1u);
  EXPECT_NE(result.notes[0].find("1 of 3"), std::string::npos)
      << result.notes[0];

  const DatasetManifest m = ReadDatasetManifest(result.manifest);
  EXPECT_EQ(m.name, "tum-rgbd_dataset_freiburg1_xyz");
  const Trajectory gt = ReadTum(m.Query("query").ground_truth);
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_NEAR(gt[0].t, 4 / 30.0, 1e-6);  // Relative to the first image.
  ExpectSamePose(gt[0].world_from_cam, PoseOf(4));
  ExpectSamePose(gt[1].world_from_cam, PoseOf(5));
  FrameSourceOptions fo;
  fo.times = m.survey.times;
  EXPECT_EQ(OpenFrameSource(m.survey.video.string(), fo)->frame_count(), 4);
}

TEST(TumRgbd, KnownIntrinsicsAndRefusals) {
  const fs::path dir = testing_util::TempDir("vl_import");
  fs::create_directories(dir / "freiburg3_walk");
  const fs::path root = MakeTum(dir / "freiburg3_walk", 4);
  ImportOptions options;
  options.force = true;
  auto error = [&] {
    return ErrorOf([&] { ImportTumRgbd(root, dir / "out", options); });
  };
  // Known freiburg3 intrinsics are for 640x480 images: our 64x48 are refused.
  std::string e = error();
  EXPECT_NE(e.find("size differs"), std::string::npos) << e;

  std::ofstream(root / "groundtruth.txt") << "5000 0 0 0 0 0 0 1\n";
  e = error();
  EXPECT_NE(e.find("no image"), std::string::npos) << e;

  std::ofstream(root / "groundtruth.txt")
      << "1000 0 0 0 0 0 0 1\n999 0 0 0 0 0 0 1\n";
  e = error();
  EXPECT_NE(e.find("do not increase"), std::string::npos) << e;

  std::ofstream(root / "rgb.txt", std::ios::app) << "1001.0 rgb/missing.png\n";
  e = error();
  EXPECT_NE(e.find("missing.png does not exist"), std::string::npos) << e;

  fs::create_directories(dir / "lab");
  const fs::path other = MakeTum(dir / "lab", 4);
  e = ErrorOf([&] { ImportTumRgbd(other, dir / "out2", options); });
  EXPECT_NE(e.find("--camera"), std::string::npos) << e;
}

// ImportDataset picks the importer by kind and the folder by sequence, and
// refuses what no importer takes.
TEST(ImportDataset, DispatchesByKindAndFolder) {
  const fs::path dir = testing_util::TempDir("vl_import");
  MakeStrecha(dir / "sets" / "fountain-P3", 3);
  ImportOptions options;
  ImportResult result =
      ImportDataset("strecha", dir / "sets", "fountain-P3", dir / "a", options);
  EXPECT_EQ(ReadDatasetManifest(result.manifest).name, "strecha-fountain-P3");
  result = ImportDataset("strecha", dir / "sets" / "fountain-P3", "", dir / "b",
                         options);
  EXPECT_EQ(result.sequences.at(0).frames, 3);

  EXPECT_THROW(
      ImportDataset("strecha", dir / "sets", "none", dir / "c", options),
      UsageError);
  EXPECT_THROW(ImportDataset("nuscenes", dir / "sets", "", dir / "c", options),
               UsageError);
  options.survey = FrameRange{0, 1};
  options.query = FrameRange{1, 2};
  const std::string e = ErrorOf([&] {
    ImportDataset("strecha", dir / "sets", "fountain-P3", dir / "c", options);
  });
  EXPECT_NE(e.find("every image"), std::string::npos) << e;
  // KITTI's default sequence is 07.
  const std::string kitti = ErrorOf(
      [&] { ImportDataset("kitti", dir / "sets", "", dir / "c", options); });
  EXPECT_NE(kitti.find("07"), std::string::npos) << kitti;
}

}  // namespace
}  // namespace vl
