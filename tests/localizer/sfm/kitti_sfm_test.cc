// End-to-end check of features, matching and COLMAP mapping on real data:
// KITTI odometry sequence 07 (first 160 frames), even frames only. Prints the
// figures (registered frames, time per stage, trajectory error after a Sim3
// fit to the ground truth).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "localizer/base/opencv_interop.h"
#include "localizer/base/process.h"
#include "localizer/features/sift.h"
#include "localizer/geometry/similarity.h"
#include "localizer/matching/matching.h"
#include "localizer/sfm/colmap_database.h"
#include "localizer/sfm/colmap_model.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

fs::path DataDir() {
  if (const char* env = std::getenv("VL_DATA_DIR")) return env;
  return vl::testing_util::SourceDir() / ".." / "shared" / "datasets";
}

// Camera centres of the KITTI ground truth (3x4 world_from_cam per line).
std::vector<Eigen::Vector3d> ReadKittiCentres(const fs::path& path) {
  std::vector<Eigen::Vector3d> centres;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    double m[12];
    for (double& v : m) s >> v;
    if (s) centres.emplace_back(m[3], m[7], m[11]);
  }
  return centres;
}

TEST(KittiSfm, Sequence07EvenFrames) {
  const fs::path seq = DataDir() / "kitti" / "sequences" / "07";
  if (!fs::exists(seq / "image_0" / "000000.png")) {
    GTEST_SKIP() << "KITTI 07 not found under " << DataDir()
                 << " (set VL_DATA_DIR)";
  }
  ProcessOptions colmap_help;
  colmap_help.argv = {"colmap", "-h"};
  colmap_help.capture_stdout = colmap_help.capture_stderr = true;
  if (!RunProcess(colmap_help).ok()) GTEST_SKIP() << "colmap not on PATH";
  const Camera camera =
      Camera::Pinhole(1226, 370, 707.0912, 707.0912, 601.8873, 183.1104);
  ThreadPool pool(2);

  std::vector<int> frames;
  for (int f = 0; f < 160; f += 2) {
    if (fs::exists(seq / "image_0" / cv::format("%06d.png", f)))
      frames.push_back(f);
  }
  ASSERT_GE(frames.size(), 70u);

  SiftOptions sift;
  sift.max_features = 4000;
  sift.tile_size_px = 320;
  const Clock::time_point t_extract = Clock::now();
  std::vector<FrameFeatures> features(frames.size());
  pool.ParallelFor(0, frames.size(), [&](size_t i) {
    const cv::Mat grey = cv::imread(
        (seq / "image_0" / cv::format("%06d.png", frames[i])).string(),
        cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(grey.empty());
    features[i] = ExtractSift(ToImage(grey), sift, nullptr);
  });
  const double extract_s = Seconds(t_extract);

  MatchingOptions matching;
  matching.schedule.window = 40;  // Video frames: about 40 m at KITTI speeds.
  matching.schedule.full_gap_frames = 10;
  matching.schedule.UseOnly(true, false, false);
  matching.schedule.start_budget = 800;
  matching.schedule.min_budget = 200;
  const MatchingResult matches = MatchFrames(PlacesAtFrameRate(frames, 10.0),
                                             features, camera, matching, &pool);

  const fs::path dir = fs::temp_directory_path() /
                       ("vl_kitti_sfm_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Clock::time_point t_db = Clock::now();
  WriteColmapDatabase(dir / "database.db", camera, frames, features,
                      matches.pairs);
  const double db_s = Seconds(t_db);
  MapperOptions mapper;
  const MapperResult r =
      RunColmapMapper(dir / "database.db", dir / "work", mapper, &pool);
  ASSERT_TRUE(r.success) << r.failure_reason;

  double rms_m = -1.0;
  const std::vector<Eigen::Vector3d> truth =
      ReadKittiCentres(DataDir() / "kitti" / "poses" / "07.txt");
  std::vector<Eigen::Vector3d> src, dst;
  for (const auto& [frame, image] : r.reconstruction.images) {
    if (frame < static_cast<int>(truth.size())) {
      src.push_back(image.cam_from_world.Inverse().translation);
      dst.push_back(truth[frame]);
    }
  }
  Sim3Options sim3;
  sim3.robust = false;
  const Sim3Result fit = EstimateSim3(src, dst, sim3);
  if (fit.ok()) rms_m = fit.rms_m;

  double keypoints = 0;
  for (const FrameFeatures& f : features) keypoints += f.keypoints.size();
  std::cout << "KITTI 07: " << frames.size() << " frames, "
            << keypoints / frames.size() << " keypoints/frame\n"
            << "  extract " << extract_s << " s ("
            << 1000 * extract_s / frames.size() << " ms/frame on 2 threads)\n"
            << "  match " << matches.total_s << " s wall ("
            << matches.pairs.size() << " pairs, " << matches.pairs_verified
            << " verified; index " << matches.index_s << " s, match "
            << matches.match_s << " s, verify " << matches.verify_s
            << " s summed over threads)\n"
            << "  database " << db_s << " s, mapper " << r.seconds << " s\n"
            << "  registered " << r.stats.registered_frames << "/"
            << frames.size() << ", " << r.models.size() << " sub-models, "
            << r.stats.points << " points, track " << r.stats.mean_track_length
            << ", error " << r.stats.mean_reprojection_error_px
            << " px, centre RMS after Sim3 " << rms_m << " m\n";
  RecordProperty("registered_frames", r.stats.registered_frames);
  EXPECT_GE(r.stats.registered_frames, static_cast<int>(0.95 * frames.size()));
  EXPECT_LT(r.stats.mean_reprojection_error_px, 1.5);
  if (fit.ok()) {
    EXPECT_LT(rms_m, 1.0);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
