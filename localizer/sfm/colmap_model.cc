#include "localizer/sfm/colmap_model.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

#include <spdlog/spdlog.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

extern char** environ;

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
    if (model >= 4) {
      c.model = Camera::Model::kOpenCV;
      c.k1 = p[4];
      c.k2 = p[5];
      c.p1 = p[6];
      c.p2 = p[7];
      if (model == 6) c.k3 = p[8];
    }
  }
  // COLMAP's pixel centres are at .5.
  c.cx -= 0.5;
  c.cy -= 0.5;
  return c;
}

std::string LastLines(const std::filesystem::path& path, int count) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    lines.push_back(line);
    if (static_cast<int>(lines.size()) > count) lines.pop_front();
  }
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : " | ") + l;
  return out;
}

// Runs argv with stdout and stderr appended to `log`; returns the exit status
// (or -1 if it could not start or was killed).
int RunLogged(const std::vector<std::string>& args,
              const std::filesystem::path& log, std::string* why) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc =
      posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    *why = "cannot start " + args[0] + ": " + std::strerror(rc);
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      *why = std::string("waitpid: ") + std::strerror(errno);
      return -1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  *why = args[0] + " killed by signal " + std::to_string(WTERMSIG(status));
  return -1;
}

}  // namespace

Reconstruction ReadColmapBinaryModel(const std::filesystem::path& dir) {
  Reconstruction rec;
  constexpr uint64_t kMaxCount = 1ull << 32;
  std::unordered_map<uint32_t, int> frame_of_image;
  std::unordered_map<uint32_t, std::vector<Eigen::Vector2f>> keypoints_of_image;
  {
    BinaryReader in(dir / "cameras.bin");
    const uint64_t n = in.ReadCount(kMaxCount);
    if (n != 1) {
      throw FileError(in.path(),
                      "expected one camera, found " + std::to_string(n));
    }
    rec.camera = ReadCamera(in);
  }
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
  std::vector<std::string> args = {
      options.colmap,
      "mapper",
      "--database_path",
      database.string(),
      "--image_path",
      image_path.string(),
      "--output_path",
      output_path.string(),
      "--random_seed",
      std::to_string(options.seed),
      "--Mapper.ba_refine_focal_length",
      "0",
      "--Mapper.ba_refine_principal_point",
      "0",
      "--Mapper.ba_refine_extra_params",
      "0",
      "--Mapper.extract_colors",
      "0",
      "--Mapper.num_threads",
      std::to_string(threads),
      "--Mapper.min_num_matches",
      std::to_string(options.min_num_matches),
      "--Mapper.min_model_size",
      std::to_string(options.min_model_size),
      "--Mapper.multiple_models",
      options.multiple_models ? "1" : "0",
      "--Mapper.init_max_forward_motion",
      std::to_string(options.init_max_forward_motion),
      "--Mapper.init_min_tri_angle",
      std::to_string(options.init_min_tri_angle),
      "--Mapper.init_min_num_inliers",
      std::to_string(options.init_min_num_inliers),
      "--Mapper.ba_global_max_num_iterations",
      std::to_string(options.ba_global_max_num_iterations),
      "--Mapper.ba_global_images_ratio",
      std::to_string(options.ba_global_images_ratio),
      "--Mapper.ba_global_points_ratio",
      std::to_string(options.ba_global_points_ratio)};
  if (options.init_image_id1 > 0) {
    args.insert(
        args.end(),
        {"--Mapper.init_image_id1", std::to_string(options.init_image_id1),
         "--Mapper.init_image_id2", std::to_string(options.init_image_id2)});
  }
  return args;
}

namespace {

// The sub-models the mapper wrote under `sparse` into `result->models`,
// largest first (most registered frames, then most points), and the largest
// into `result->reconstruction`. False, with the failure reason, when one is
// unreadable or there is none.
bool ReadLargestSubModel(const std::filesystem::path& sparse,
                         MapperResult* result) {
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
        "colmap mapper produced no model; last log lines: " +
        LastLines(result->log_path, 5);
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
  std::string why;
  const int status = RunLogged(args, result.log_path, &why);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (status != 0) {
    result.failure_reason =
        (status < 0
             ? why
             : "colmap mapper exited with status " + std::to_string(status)) +
        "; last log lines: " + LastLines(result.log_path, 5);
    return result;
  }

  if (!ReadLargestSubModel(sparse, &result)) return result;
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
