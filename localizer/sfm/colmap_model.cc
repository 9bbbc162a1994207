#include "localizer/sfm/colmap_model.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

#include <spdlog/spdlog.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geometry/trajectory_io.h"
#include "localizer/sfm/colmap_commands.h"

namespace vl {
namespace {

constexpr uint64_t kInvalidPoint3DId = std::numeric_limits<uint64_t>::max();

// Little-endian binary reader that names the file in its errors.
class BinaryReader {
 public:
  explicit BinaryReader(const std::filesystem::path& path)
      : path_(path.string()) {
    stream_.open(path, std::ios::binary);
    if (!stream_) throw FileError(path_, "cannot open");
  }
  template <typename T>
  T Read() {
    T value;
    stream_.read(reinterpret_cast<char*>(&value), sizeof(T));
    if (!stream_) throw FileError(path_, "truncated COLMAP binary file");
    return value;
  }
  std::string ReadString() {
    std::string s;
    std::getline(stream_, s, '\0');
    if (!stream_) throw FileError(path_, "truncated COLMAP binary file");
    return s;
  }
  // Guards against absurd counts from a corrupt file before allocating.
  uint64_t ReadCount(uint64_t limit) {
    const uint64_t n = Read<uint64_t>();
    if (n > limit)
      throw FileError(path_, "corrupt COLMAP binary file (count " +
                                 std::to_string(n) + ")");
    return n;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream stream_;
};

Camera ReadCamera(BinaryReader& in) {
  in.Read<uint32_t>();  // camera_id: vl models have a single camera.
  const int model = in.Read<int32_t>();
  const uint64_t width = in.Read<uint64_t>();
  const uint64_t height = in.Read<uint64_t>();
  int num_params = 0;
  switch (model) {
    case 0:
      num_params = 3;
      break;  // SIMPLE_PINHOLE f cx cy
    case 1:
      num_params = 4;
      break;  // PINHOLE fx fy cx cy
    case 2:
      num_params = 4;
      break;  // SIMPLE_RADIAL f cx cy k
    case 3:
      num_params = 5;
      break;  // RADIAL f cx cy k1 k2
    case 4:
      num_params = 8;
      break;  // OPENCV fx fy cx cy k1 k2 p1 p2
    case 5:
      num_params = 8;
      break;  // OPENCV_FISHEYE fx fy cx cy k1 k2 k3 k4
    case 6:
      num_params = 12;
      break;  // FULL_OPENCV ... k3 k4 k5 k6
    default:
      throw FileError(in.path(), "unsupported COLMAP camera model " +
                                     std::to_string(model));
  }
  std::vector<double> p(num_params);
  for (double& v : p) v = in.Read<double>();
  Camera c;
  c.width = static_cast<int>(width);
  c.height = static_cast<int>(height);
  if (model == 0 || model == 2 || model == 3) {
    c.fx = c.fy = p[0];
    c.cx = p[1];
    c.cy = p[2];
    if (model != 0) {
      c.model = Camera::Model::kOpenCV;
      c.k1 = p[3];
      if (model == 3) c.k2 = p[4];
    }
  } else {
    c.fx = p[0];
    c.fy = p[1];
    c.cx = p[2];
    c.cy = p[3];
    if (model == 5) {
      c.model = Camera::Model::kFisheye;
      c.k1 = p[4];
      c.k2 = p[5];
      c.k3 = p[6];
      c.k4 = p[7];
    } else if (model >= 4) {
      c.model = Camera::Model::kOpenCV;
      c.k1 = p[4];
      c.k2 = p[5];
      c.p1 = p[6];
      c.p2 = p[7];
      if (model == 6) {
        c.k3 = p[8];
        c.k4 = p[9];
        c.k5 = p[10];
        c.k6 = p[11];
      }
    }
  }
  // COLMAP's pixel centres are at .5.
  c.cx -= 0.5;
  c.cy -= 0.5;
  return c;
}

}  // namespace

Camera ReadColmapCamera(const std::filesystem::path& dir) {
  BinaryReader in(dir / "cameras.bin");
  const uint64_t n = in.ReadCount(1ull << 32);
  if (n != 1) {
    throw FileError(in.path(),
                    "expected one camera, found " + std::to_string(n));
  }
  return ReadCamera(in);
}

Reconstruction ReadColmapBinaryModel(const std::filesystem::path& dir) {
  Reconstruction rec;
  constexpr uint64_t kMaxCount = 1ull << 32;
  std::unordered_map<uint32_t, int> frame_of_image;
  std::unordered_map<uint32_t, std::vector<Eigen::Vector2f>> keypoints_of_image;
  rec.camera = ReadColmapCamera(dir);
  {
    BinaryReader in(dir / "images.bin");
    const uint64_t n = in.ReadCount(kMaxCount);
    for (uint64_t i = 0; i < n; ++i) {
      const uint32_t image_id = in.Read<uint32_t>();
      double q[4], t[3];
      for (double& v : q) v = in.Read<double>();
      for (double& v : t) v = in.Read<double>();
      in.Read<uint32_t>();  // camera_id
      const std::string name = in.ReadString();
      const uint64_t num_points2d = in.ReadCount(kMaxCount);
      std::vector<Eigen::Vector2f>& xy = keypoints_of_image[image_id];
      xy.resize(num_points2d);
      for (uint64_t k = 0; k < num_points2d; ++k) {
        // COLMAP's pixel centres are at .5.
        const double x = in.Read<double>() - 0.5;
        const double y = in.Read<double>() - 0.5;
        xy[k] = Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y));
        in.Read<uint64_t>();
      }
      const int frame = FrameIndexFromImageName(name);
      if (frame < 0) {
        throw FileError(in.path(),
                        "image name '" + name + "' does not name a frame");
      }
      ReconstructedImage image;
      image.frame_index = frame;
      image.cam_from_world = Rigid3d(Eigen::Quaterniond(q[0], q[1], q[2], q[3]),
                                     Eigen::Vector3d(t[0], t[1], t[2]));
      rec.images[frame] = image;
      frame_of_image[image_id] = frame;
    }
  }
  {
    BinaryReader in(dir / "points3D.bin");
    const uint64_t n = in.ReadCount(kMaxCount);
    rec.points.reserve(n);
    for (uint64_t i = 0; i < n; ++i) {
      ReconstructedPoint p;
      in.Read<uint64_t>();  // point3D_id
      for (int k = 0; k < 3; ++k) p.xyz[k] = in.Read<double>();
      for (int k = 0; k < 3; ++k) in.Read<uint8_t>();  // colour
      p.error_px = in.Read<double>();
      const uint64_t track_length = in.ReadCount(kMaxCount);
      p.track.reserve(track_length);
      for (uint64_t k = 0; k < track_length; ++k) {
        const uint32_t image_id = in.Read<uint32_t>();
        const uint32_t point2d = in.Read<uint32_t>();
        const auto it = frame_of_image.find(image_id);
        if (it == frame_of_image.end()) {
          throw FileError(in.path(), "track refers to unknown image " +
                                         std::to_string(image_id));
        }
        const std::vector<Eigen::Vector2f>& xy = keypoints_of_image[image_id];
        if (point2d >= xy.size()) {
          throw FileError(in.path(), "track refers to a missing 2D point");
        }
        p.track.push_back({it->second, static_cast<int>(point2d), xy[point2d]});
      }
      rec.points.push_back(std::move(p));
    }
  }
  return rec;
}

std::map<std::string, Rigid3d> ReadColmapImagesTxt(
    const std::filesystem::path& images_txt) {
  std::map<std::string, Rigid3d> images;
  for (const StampedPose& pose : ReadColmapImages(images_txt)) {
    images[pose.name] = pose.world_from_cam;
  }
  return images;
}

void MapperOptions::Check() const {
  CheckOption(!colmap.empty(), "mapper.colmap must name the COLMAP executable");
  CheckOption(min_num_matches >= 5, "mapper.min_num_matches must be >= 5");
  CheckOption(min_model_size >= 2, "mapper.min_model_size must be >= 2");
  CheckOption(init_max_forward_motion > 0.0 && init_max_forward_motion <= 1.0,
              "mapper.init_max_forward_motion must be in (0, 1]");
  CheckOption(init_min_tri_angle > 0.0 && init_min_tri_angle < 90.0,
              "mapper.init_min_tri_angle must be in (0, 90) degrees");
  CheckOption(init_min_num_inliers >= 8,
              "mapper.init_min_num_inliers must be >= 8");
  CheckOption((init_image_id1 == -1 && init_image_id2 == -1) ||
                  (init_image_id1 >= 1 && init_image_id2 >= 1 &&
                   init_image_id1 != init_image_id2),
              "mapper.init_image_id1/2 must both be -1 or two distinct "
              "ids >= 1");
  CheckOption(ba_global_max_num_iterations >= 1,
              "mapper.ba_global_max_num_iterations must be >= 1");
  CheckOption(ba_global_images_ratio > 1.0 && ba_global_points_ratio > 1.0,
              "mapper.ba_global_images_ratio and ba_global_points_ratio must "
              "be > 1");
}

std::vector<std::string> ColmapMapperArguments(
    const std::filesystem::path& database,
    const std::filesystem::path& image_path,
    const std::filesystem::path& output_path, const MapperOptions& options,
    int threads) {
  ColmapMapperCommand c;
  c.database_path = database;
  c.image_path = image_path;
  c.output_path = output_path;
  c.random_seed = options.seed;
  c.refine_intrinsics = options.refine_intrinsics;
  c.extract_colors = false;
  c.num_threads = threads;
  c.min_num_matches = options.min_num_matches;
  c.min_model_size = options.min_model_size;
  c.multiple_models = options.multiple_models;
  c.init_max_forward_motion = options.init_max_forward_motion;
  c.init_min_tri_angle = options.init_min_tri_angle;
  c.init_min_num_inliers = options.init_min_num_inliers;
  c.ba_global_max_num_iterations = options.ba_global_max_num_iterations;
  c.ba_global_images_ratio = options.ba_global_images_ratio;
  c.ba_global_points_ratio = options.ba_global_points_ratio;
  if (options.init_image_id1 > 0) {
    c.init_image_id1 = options.init_image_id1;
    c.init_image_id2 = options.init_image_id2;
  }
  std::vector<std::string> args = ColmapMapperArgs(c);
  args.insert(args.begin(), options.colmap);
  return args;
}

namespace {

// The sub-models the mapper wrote under `sparse` into `result->models`,
// largest first (most registered frames, then most points), and the largest
// into `result->reconstruction`. False, with the failure reason, when one is
// unreadable or there is none (`log_tail`, the mapper's last log lines, in
// the reason).
bool ReadLargestSubModel(const std::filesystem::path& sparse,
                         const std::string& log_tail, MapperResult* result) {
  std::vector<Reconstruction> models;
  for (const auto& entry : std::filesystem::directory_iterator(sparse)) {
    if (!entry.is_directory() ||
        !std::filesystem::exists(entry.path() / "images.bin")) {
      continue;
    }
    try {
      Reconstruction rec = ReadColmapBinaryModel(entry.path());
      result->models.push_back({entry.path(),
                                static_cast<int>(rec.images.size()),
                                static_cast<int>(rec.points.size())});
      models.push_back(std::move(rec));
    } catch (const FileError& e) {
      result->failure_reason = e.what();
      return false;
    }
  }
  if (models.empty()) {
    result->failure_reason =
        "colmap mapper produced no model; last log lines: " + log_tail;
    return false;
  }
  std::vector<int> order(models.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return result->models[a].registered_frames >
               result->models[b].registered_frames ||
           (result->models[a].registered_frames ==
                result->models[b].registered_frames &&
            result->models[a].points > result->models[b].points);
  });
  std::vector<SubModelSummary> sorted;
  for (int i : order) sorted.push_back(result->models[i]);
  result->models = sorted;
  result->reconstruction = std::move(models[order.front()]);
  return true;
}

}  // namespace

MapperResult RunColmapMapper(const std::filesystem::path& database,
                             const std::filesystem::path& work_dir,
                             const MapperOptions& options,
                             const ThreadPool* pool) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  MapperResult result;
  const std::filesystem::path sparse = work_dir / "sparse";
  const std::filesystem::path images = work_dir / "images";
  EnsureWritableDirectory(work_dir);
  std::error_code ec;
  std::filesystem::remove_all(sparse, ec);
  EnsureWritableDirectory(sparse);
  // The mapper wants an image folder even though it reads no pixels with
  // extract_colors off.
  EnsureWritableDirectory(images);
  result.log_path = work_dir / "mapper.log";

  int threads = options.num_threads;
  if (threads <= 0)
    threads = pool != nullptr ? pool->num_threads() : ResolveThreadCount(0);
  const std::vector<std::string> args =
      ColmapMapperArguments(database, images, sparse, options, threads);
  spdlog::info("sfm: running colmap mapper ({} threads), log {}", threads,
               result.log_path.string());
  const ColmapRunResult run =
      RunColmap(args.front(), {args.begin() + 1, args.end()}, result.log_path);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (!run.ok) {
    result.failure_reason = run.error;
    return result;
  }

  if (!ReadLargestSubModel(sparse, run.log_tail, &result)) return result;
  result.stats = ComputeStats(result.reconstruction);
  result.success = true;
  for (size_t i = 1; i < result.models.size(); ++i) {
    spdlog::warn("sfm: discarded sub-model {} with {} frames, {} points",
                 result.models[i].dir.string(),
                 result.models[i].registered_frames, result.models[i].points);
  }
  spdlog::info(
      "sfm: {} frames registered, {} points, track {:.2f}, error {:.2f} px in "
      "{:.1f} s",
      result.stats.registered_frames, result.stats.points,
      result.stats.mean_track_length, result.stats.mean_reprojection_error_px,
      result.seconds);
  return result;
}

}  // namespace vl
