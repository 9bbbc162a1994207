#include "evaluation/importers/importers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <spdlog/spdlog.h>
#include <Eigen/Dense>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "evaluation/importers/import_files.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/geometry/tum.h"

namespace vl {
namespace fs = std::filesystem;
namespace {

// One frame of a source sequence.
struct SourceFrame {
  fs::path image;
  double t = 0.0;  // Seconds.
  std::optional<Rigid3d> world_from_cam;
};

std::vector<double> Numbers(const std::string& text, const fs::path& file,
                            int line) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(token, &used));
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      throw FileError(file.string(), "line " + std::to_string(line) + ": '" +
                                         token + "' is not a number");
    }
  }
  return values;
}

// The rotation of a 3x3 matrix that must be one (orthonormal, det +1).
Eigen::Matrix3d CheckedRotation(const Eigen::Matrix3d& r, const fs::path& file,
                                const std::string& where) {
  if (!r.allFinite() ||
      (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() >
          1e-3 ||
      r.determinant() < 0.0) {
    throw FileError(file.string(), where + ": not a rotation matrix");
  }
  return r;
}

void CheckIncreasing(const std::vector<double>& times, const fs::path& file) {
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      throw FileError(file.string(), "timestamps do not increase at entry " +
                                         std::to_string(i) + " (" +
                                         std::to_string(times[i]) + " after " +
                                         std::to_string(times[i - 1]) + ")");
    }
  }
}

std::vector<fs::path> ImagesIn(const fs::path& folder,
                               const std::vector<std::string>& exts) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw FileError(folder.string(), "no such folder");
  std::vector<fs::path> images;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
      return static_cast<char>(std::tolower(c));
    });
    if (entry.is_regular_file() &&
        std::find(exts.begin(), exts.end(), ext) != exts.end()) {
      images.push_back(entry.path());
    }
  }
  std::sort(images.begin(), images.end(),
            [](const fs::path& a, const fs::path& b) {
              return NaturalLess(a.filename().string(), b.filename().string());
            });
  if (images.empty()) throw FileError(folder.string(), "holds no images");
  return images;
}

cv::Size ImageSize(const fs::path& image) {
  const cv::Mat mat = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (mat.empty())
    throw FileError(image.string(), "cannot be decoded as an image");
  return mat.size();
}

std::string FrameName(int index, const fs::path& source) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d", index);
  return name + source.extension().string();
}

// An empty folder out/name for a sequence's images.
fs::path PrepareFolder(const fs::path& out, const std::string& name,
                       bool force) {
  const fs::path folder = out / name;
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_empty(folder, ec)) {
    if (!force) {
      throw FileError(folder.string(),
                      "exists and is not empty (use --force to replace it)");
    }
    fs::remove_all(folder, ec);
    if (ec) throw FileError(folder.string(), "cannot remove: " + ec.message());
  }
  EnsureWritableDirectory(folder);
  return folder;
}

struct SequenceWriter {
  const fs::path& out;
  const ImportOptions& options;

  // Writes the images (through `write_image`, or linked), the times file and
  // the ground truth of `frames` as sequence `name`.
  Sequence Write(const std::string& name,
                 const std::vector<SourceFrame>& frames,
                 const std::string& kind, ImportResult* result,
                 const std::function<void(const SourceFrame&, const fs::path&)>&
                     write_image = nullptr) const {
    const fs::path folder = PrepareFolder(out, name, options.force);
    ProgressMeter meter("import " + name, static_cast<long>(frames.size()),
                        options.progress);
    std::string times;
    Trajectory gt;
    ImportedSequence info{name, static_cast<int>(frames.size()), 0};
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const SourceFrame& f = frames[i];
      const fs::path target = folder / FrameName(static_cast<int>(i), f.image);
      if (write_image) {
        write_image(f, target);
      } else {
        LinkOrCopy(f.image, target, options.copy);
      }
      char line[64];
      std::snprintf(line, sizeof(line), "%.6f\n", f.t);
      times += line;
      if (f.world_from_cam) {
        gt.push_back(StampedPose{f.t, *f.world_from_cam, true});
        ++info.frames_with_ground_truth;
      }
      meter.Update(static_cast<long>(i + 1));
    }
    Sequence s;
    s.name = name;
    s.video = folder;
    s.times = out / (name + "_times.txt");
    WriteFileAtomic(s.times, times);
    if (!gt.empty()) {
      s.ground_truth = out / (name + "_gt.txt");
      WriteTum(s.ground_truth, gt,
               "world_from_cam (docs/trajectory.md): t tx ty tz qx qy qz qw");
    }
    s.kind = kind;
    result->sequences.push_back(info);
    if (info.frames_with_ground_truth < info.frames) {
      result->notes.push_back(
          name + ": " +
          std::to_string(info.frames - info.frames_with_ground_truth) + " of " +
          std::to_string(info.frames) + " frames have no ground truth");
    }
    spdlog::info("{}: {} frames, {} with ground truth", name, info.frames,
                 info.frames_with_ground_truth);
    return s;
  }
};

// Survey and query frames by the options' ranges (default: even / odd frames).
void Split(const std::vector<SourceFrame>& frames, const ImportOptions& options,
           std::vector<SourceFrame>* survey, std::vector<SourceFrame>* query) {
  const int n = static_cast<int>(frames.size());
  if (!options.survey) {
    for (int i = 0; i < n; ++i)
      (i % 2 == 0 ? survey : query)->push_back(frames[i]);
    return;
  }
  for (const auto& [range, which, target] :
       {std::tuple{*options.survey, "survey", survey},
        std::tuple{*options.query, "query", query}}) {
    if (range.end > n) {
      throw UsageError(std::string("--") + which + " " +
                       std::to_string(range.first) + ":" +
                       std::to_string(range.end) + " exceeds the sequence's " +
                       std::to_string(n) + " frames");
    }
    target->assign(frames.begin() + range.first, frames.begin() + range.end);
  }
}

ImportResult Finish(const fs::path& out, const std::string& name,
                    const Camera& camera, const Sequence& survey,
                    const std::vector<Sequence>& queries, ImportResult result) {
  DatasetManifest m;
  m.name = name;
  m.camera = out / "camera.yaml";
  WriteCameraYaml(m.camera, camera);
  m.survey = survey;
  m.queries = queries;
  result.manifest = out / "dataset.yaml";
  WriteDatasetManifest(result.manifest, m);
  return result;
}

}  // namespace

void LinkOrCopy(const fs::path& source, const fs::path& target, bool copy) {
  std::error_code ec;
  if (copy && fs::is_directory(source)) {
    fs::copy(source, target, fs::copy_options::recursive, ec);
  } else if (copy) {
    fs::copy_file(source, target, fs::copy_options::overwrite_existing, ec);
  } else {
    fs::create_symlink(fs::absolute(source), target, ec);
  }
  if (ec)
    throw FileError(target.string(), "cannot create from " + source.string() +
                                         ": " + ec.message());
}

FrameRange ParseFrameRange(const std::string& text) {
  FrameRange r;
  char colon = 0;
  std::string rest;
  std::istringstream in(text);
  if (!(in >> r.first >> colon >> r.end) || colon != ':' || (in >> rest) ||
      r.first < 0 || r.end <= r.first) {
    throw UsageError("frame range '" + text + "' is not A:B with 0 <= A < B");
  }
  return r;
}

void ImportOptions::Check() const {
  CheckOption(survey.has_value() == query.has_value(),
              "give both a survey and a query frame range, or neither");
  CheckOption(max_size >= 0, "max_size must not be negative");
  CheckOption(association_tolerance_s > 0,
              "association_tolerance_s must be positive");
}

ImportResult ImportKitti(const fs::path& root, const std::string& sequence,
                         const fs::path& out, const ImportOptions& options) {
  options.Check();
  const fs::path seq = root / "sequences" / sequence;
  const fs::path calib = seq / "calib.txt";
  const fs::path times_file = seq / "times.txt";
  const fs::path poses_file = root / "poses" / (sequence + ".txt");

  std::optional<Camera> camera;
  for (const auto& [number, line] : DataLines(ReadFile(calib))) {
    if (line.rfind("P0:", 0) != 0) continue;
    const std::vector<double> p = Numbers(line.substr(3), calib, number);
    if (p.size() != 12) {
      throw FileError(calib.string(), "line " + std::to_string(number) +
                                          ": P0 needs 12 values");
    }
    camera = Camera::Pinhole(0, 0, p[0], p[5], p[2], p[6]);
  }
  if (!camera) throw FileError(calib.string(), "no P0 line");

  std::vector<double> times;
  for (const auto& [number, line] : DataLines(ReadFile(times_file))) {
    const std::vector<double> v = Numbers(line, times_file, number);
    if (v.size() != 1) {
      throw FileError(
          times_file.string(),
          "line " + std::to_string(number) + ": expected one time in seconds");
    }
    times.push_back(v[0]);
  }
  CheckIncreasing(times, times_file);

  std::vector<Rigid3d> poses;
  for (const auto& [number, line] : DataLines(ReadFile(poses_file))) {
    const std::vector<double> v = Numbers(line, poses_file, number);
    const std::string where = "line " + std::to_string(number);
    if (v.size() != 12)
      throw FileError(poses_file.string(), where + ": expected 12 values");
    Eigen::Matrix3d r;
    r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    poses.emplace_back(CheckedRotation(r, poses_file, where),
                       Eigen::Vector3d(v[3], v[7], v[11]));
  }

  const std::vector<fs::path> images = ImagesIn(seq / "image_0", {".png"});
  if (images.size() != times.size() || poses.size() != times.size()) {
    throw FileError(seq.string(),
                    std::to_string(images.size()) + " images in image_0, " +
                        std::to_string(times.size()) +
                        " times in times.txt and " +
                        std::to_string(poses.size()) + " poses in " +
                        poses_file.string() + " do not line up");
  }
  const cv::Size size = ImageSize(images.front());
  camera->width = size.width;
  camera->height = size.height;
  std::string why;
  if (!camera->IsValid(&why)) throw FileError(calib.string(), "P0: " + why);

  std::vector<SourceFrame> frames;
  for (std::size_t i = 0; i < images.size(); ++i) {
    frames.push_back(SourceFrame{images[i], times[i], poses[i]});
  }
  std::vector<SourceFrame> survey, query;
  Split(frames, options, &survey, &query);
  EnsureWritableDirectory(out);
  ImportResult result;
  const SequenceWriter writer{out, options};
  const Sequence s = writer.Write("survey", survey, "continuous", &result);
  const Sequence q = writer.Write("query", query, "continuous", &result);
  return Finish(out, "kitti-" + sequence, *camera, s, {q}, std::move(result));
}

namespace {

// Every number of a whitespace-separated text file, comments skipped.
std::vector<double> NumbersIn(const fs::path& file) {
  std::vector<double> values;
  for (const auto& [number, line] : DataLines(ReadFile(file))) {
    for (double v : Numbers(line, file, number)) values.push_back(v);
  }
  return values;
}

using RowMajor3d =
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

// images/K.txt: the set's 3x3 intrinsics matrix.
Eigen::Matrix3d ReadStrechaK(const fs::path& k_file) {
  const std::vector<double> k_values = NumbersIn(k_file);
  if (k_values.size() != 9)
    throw FileError(k_file.string(), "expected a 3x3 matrix");
  return RowMajor3d(k_values.data());
}

// One camera file per image, or a FileError on the cameras folder.
void CheckStrechaCameraCount(const fs::path& cameras, const fs::path& folder,
                             std::size_t images) {
  std::error_code ec;
  int camera_files = 0;
  if (fs::is_directory(cameras, ec)) {
    for (const auto& entry : fs::directory_iterator(cameras)) {
      camera_files += entry.path().extension() == ".camera";
    }
  }
  if (camera_files != static_cast<int>(images)) {
    throw FileError(cameras.string(), std::to_string(camera_files) +
                                          " camera files for " +
                                          std::to_string(images) +
                                          " images in " + folder.string());
  }
}

// A gt_dense_cameras/<image>.camera file: K (which must be the set's),
// distortion (which must be zero), R, the centre C and the image size.
struct StrechaCamera {
  Rigid3d world_from_cam;
  int width = 0, height = 0;  // Pixels.
};

StrechaCamera ReadStrechaCamera(const fs::path& file, const Eigen::Matrix3d& k,
                                const fs::path& k_file) {
  const std::vector<double> v = NumbersIn(file);
  if (v.size() != 26) {
    throw FileError(file.string(),
                    "expected 26 values (K, distortion, R, C, size), got " +
                        std::to_string(v.size()));
  }
  const Eigen::Matrix3d ki = RowMajor3d(v.data());
  if ((ki - k).cwiseAbs().maxCoeff() > 1e-6 * k.cwiseAbs().maxCoeff()) {
    throw FileError(file.string(), "K differs from " + k_file.string());
  }
  if (v[9] != 0.0 || v[10] != 0.0 || v[11] != 0.0) {
    throw FileError(file.string(), "non-zero distortion is not supported");
  }
  const Eigen::Matrix3d r = RowMajor3d(v.data() + 12);
  const Eigen::Vector3d c(v[21], v[22], v[23]);
  return {Rigid3d(CheckedRotation(r, file, "R"), c), static_cast<int>(v[24]),
          static_cast<int>(v[25])};
}

// The camera as downscaled to `max_size` pixels on its longest side (as is
// when it is not larger, or max_size is 0).
Camera ScaledToMaxSize(const Camera& camera, int max_size) {
  const int longest = std::max(camera.width, camera.height);
  if (max_size <= 0 || longest <= max_size) return camera;
  Camera out = camera.Scaled(static_cast<double>(max_size) / longest);
  // Sizes are rounded to whole pixels, so each axis has its own exact factor.
  const double sx = static_cast<double>(out.width) / camera.width;
  const double sy = static_cast<double>(out.height) / camera.height;
  out.fx = camera.fx * sx;
  out.cx = (camera.cx + 0.5) * sx - 0.5;
  out.fy = camera.fy * sy;
  out.cy = (camera.cy + 0.5) * sy - 0.5;
  return out;
}

// Decodes the image to check it is `camera`'s size; writes it as `scaled`
// (a JPEG) when that is smaller, else links or copies it.
void WriteScaledImage(const SourceFrame& f, const fs::path& target,
                      const Camera& camera, const Camera& scaled, bool copy) {
  const cv::Mat mat = cv::imread(f.image.string(), cv::IMREAD_COLOR);
  if (mat.empty())
    throw FileError(f.image.string(), "cannot be decoded as an image");
  if (mat.cols != camera.width || mat.rows != camera.height) {
    throw FileError(f.image.string(), "is " + std::to_string(mat.cols) + "x" +
                                          std::to_string(mat.rows) +
                                          " but its camera file says " +
                                          std::to_string(camera.width) + "x" +
                                          std::to_string(camera.height));
  }
  if (scaled.width == camera.width && scaled.height == camera.height) {
    LinkOrCopy(f.image, target, copy);
    return;
  }
  cv::Mat small;
  cv::resize(mat, small, cv::Size(scaled.width, scaled.height), 0, 0,
             cv::INTER_AREA);
  std::vector<uchar> bytes;
  if (!cv::imencode(".jpg", small, bytes, {cv::IMWRITE_JPEG_QUALITY, 95})) {
    throw FileError(target.string(), "cannot encode JPEG");
  }
  WriteFileAtomic(target, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

ImportResult ImportStrecha(const fs::path& root, const fs::path& out,
                           const ImportOptions& options) {
  options.Check();
  const fs::path k_file = root / "images" / "K.txt";
  const fs::path cameras = root / "gt_dense_cameras";
  const Eigen::Matrix3d k = ReadStrechaK(k_file);
  const std::vector<fs::path> images =
      ImagesIn(root / "images", {".jpg", ".jpeg", ".png"});
  CheckStrechaCameraCount(cameras, root / "images", images.size());

  std::optional<Camera> camera;
  std::vector<SourceFrame> frames;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const fs::path file = cameras / (images[i].filename().string() + ".camera");
    const StrechaCamera c = ReadStrechaCamera(file, k, k_file);
    if (!camera) {
      camera = Camera::Pinhole(c.width, c.height, k(0, 0), k(1, 1), k(0, 2),
                               k(1, 2));
      std::string why;
      if (!camera->IsValid(&why)) throw FileError(file.string(), why);
    } else if (c.width != camera->width || c.height != camera->height) {
      throw FileError(file.string(),
                      "image size differs from the other cameras'");
    }
    frames.push_back(
        SourceFrame{images[i], static_cast<double>(i), c.world_from_cam});
  }

  const Camera out_camera = ScaledToMaxSize(*camera, options.max_size);
  const auto write_image = [&](const SourceFrame& f, const fs::path& target) {
    WriteScaledImage(f, target, *camera, out_camera, options.copy);
  };
  EnsureWritableDirectory(out);
  ImportResult result;
  const SequenceWriter writer{out, options};
  const Sequence s =
      writer.Write("survey", frames, "intermittent", &result, write_image);
  return Finish(out, "strecha-" + root.filename().string(), out_camera, s, {},
                std::move(result));
}

namespace {

// Intrinsics of the TUM RGB-D colour cameras, from the dataset's "File Formats"
// page (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats);
// d0..d4 are OpenCV's k1 k2 p1 p2 k3.
std::optional<Camera> KnownTumCamera(const std::string& folder) {
  struct Known {
    const char* tag;
    double fx, fy, cx, cy, k1, k2, p1, p2, k3;
  };
  static const Known kKnown[] = {
      {"freiburg1", 517.3, 516.5, 318.6, 255.3, 0.2624, -0.9531, -0.0054,
       0.0026, 1.1633},
      {"freiburg2", 520.9, 521.0, 325.1, 249.7, 0.2312, -0.7849, -0.0033,
       -0.0001, 0.9172},
      {"freiburg3", 535.4, 539.2, 320.1, 247.6, 0, 0, 0, 0, 0}};
  for (const Known& k : kKnown) {
    if (folder.find(k.tag) == std::string::npos) continue;
    Camera c = Camera::Pinhole(640, 480, k.fx, k.fy, k.cx, k.cy);
    if (k.k1 != 0.0) {
      c.model = Camera::Model::kOpenCV;
      c.k1 = k.k1;
      c.k2 = k.k2;
      c.p1 = k.p1;
      c.p2 = k.p2;
      c.k3 = k.k3;
    }
    return c;
  }
  return std::nullopt;
}

// rgb.txt: "timestamp filename" per image, times increasing.
std::vector<SourceFrame> ReadTumImageList(const fs::path& root,
                                          const fs::path& rgb_file) {
  std::vector<SourceFrame> frames;
  std::vector<double> times;
  for (const auto& [number, line] : DataLines(ReadFile(rgb_file))) {
    std::istringstream in(line);
    in.imbue(std::locale::classic());
    double t = 0.0;
    std::string name, rest;
    if (!(in >> t >> name) || (in >> rest)) {
      throw FileError(rgb_file.string(), "line " + std::to_string(number) +
                                             ": expected 'timestamp filename'");
    }
    const fs::path image = root / name;
    std::error_code ec;
    if (!fs::exists(image, ec)) {
      throw FileError(rgb_file.string(), "line " + std::to_string(number) +
                                             ": " + image.string() +
                                             " does not exist");
    }
    frames.push_back(SourceFrame{image, t, std::nullopt});
    times.push_back(t);
  }
  if (frames.empty()) throw FileError(rgb_file.string(), "lists no images");
  CheckIncreasing(times, rgb_file);
  return frames;
}

// groundtruth.txt: TUM poses with rotation, times increasing, at least one.
Trajectory ReadTumGroundTruth(const fs::path& gt_file) {
  Trajectory gt;
  std::vector<double> gt_times;
  for (const auto& [number, line] : DataLines(ReadFile(gt_file))) {
    std::string why;
    std::optional<StampedPose> pose = ParseTumLine(line, &why);
    if (!pose || !pose->has_rotation) {
      throw FileError(gt_file.string(), "line " + std::to_string(number) +
                                            ": " +
                                            (pose ? "expected 8 values" : why));
    }
    gt.push_back(*pose);
    gt_times.push_back(pose->t);
  }
  CheckIncreasing(gt_times, gt_file);
  if (gt.empty()) throw FileError(gt_file.string(), "holds no poses");
  return gt;
}

// Gives each frame the nearest ground truth within `tolerance_s`, as TUM's
// associate.py does, and makes times relative to the first frame; returns
// the frames with ground truth.
int AssociateGroundTruth(const Trajectory& gt, double tolerance_s,
                         std::vector<SourceFrame>* frames) {
  std::vector<double> gt_times;
  for (const auto& p : gt) gt_times.push_back(p.t);
  const double t0 = frames->front().t;
  int with_gt = 0;
  for (SourceFrame& f : *frames) {
    const auto it = std::lower_bound(gt_times.begin(), gt_times.end(), f.t);
    std::size_t best = static_cast<std::size_t>(it - gt_times.begin());
    if (best == gt.size() || (best > 0 && std::abs(gt_times[best - 1] - f.t) <
                                              std::abs(gt_times[best] - f.t))) {
      --best;
    }
    if (std::abs(gt_times[best] - f.t) <= tolerance_s) {
      f.world_from_cam = gt[best].world_from_cam;
      ++with_gt;
    }
    f.t -= t0;
  }
  return with_gt;
}

// The camera of --camera, else the one known for the freiburg sequence; it
// must be `first_image`'s size.
Camera TumCamera(const fs::path& root, const ImportOptions& options,
                 const fs::path& first_image) {
  const cv::Size size = ImageSize(first_image);
  Camera camera;
  if (!options.camera.empty()) {
    camera = ReadCameraYaml(options.camera);
  } else if (auto known = KnownTumCamera(root.lexically_normal().string())) {
    camera = *known;
  } else {
    throw FileError(
        root.string(),
        "not a freiburg1/2/3 sequence: give the intrinsics with --camera FILE");
  }
  if (camera.width != size.width || camera.height != size.height) {
    throw FileError(first_image.string(), "size differs from the camera's");
  }
  return camera;
}

}  // namespace

ImportResult ImportTumRgbd(const fs::path& root, const fs::path& out,
                           const ImportOptions& options) {
  options.Check();
  const fs::path rgb_file = root / "rgb.txt";
  const fs::path gt_file = root / "groundtruth.txt";
  std::vector<SourceFrame> frames = ReadTumImageList(root, rgb_file);
  const Trajectory gt = ReadTumGroundTruth(gt_file);
  if (AssociateGroundTruth(gt, options.association_tolerance_s, &frames) == 0) {
    throw FileError(gt_file.string(),
                    "no image of " + rgb_file.string() +
                        " has ground truth within " +
                        std::to_string(options.association_tolerance_s) +
                        " s (do the timestamps line up?)");
  }
  const Camera camera = TumCamera(root, options, frames.front().image);

  std::vector<SourceFrame> survey, query;
  Split(frames, options, &survey, &query);
  EnsureWritableDirectory(out);
  ImportResult result;
  const SequenceWriter writer{out, options};
  const Sequence s = writer.Write("survey", survey, "continuous", &result);
  const Sequence q = writer.Write("query", query, "continuous", &result);
  std::string name = root.lexically_normal().filename().string();
  if (name.empty())
    name = root.lexically_normal().parent_path().filename().string();
  return Finish(out, "tum-" + name, camera, s, {q}, std::move(result));
}

ImportResult ImportDataset(const std::string& kind, const fs::path& root,
                           const std::string& sequence, const fs::path& out,
                           const ImportOptions& options) {
  if (kind == "kitti") {
    return ImportKitti(root, sequence.empty() ? "07" : sequence, out, options);
  }
  if (kind != "strecha" && kind != "tum") {
    throw UsageError("unknown dataset kind '" + kind +
                     "' (kitti, strecha or tum)");
  }
  if (kind == "strecha" && options.survey) {
    throw UsageError("strecha imports every image as the survey");
  }
  const fs::path folder = sequence.empty() ? root : root / sequence;
  if (!fs::is_directory(folder)) {
    throw UsageError(folder.string() + " is not a folder");
  }
  return kind == "strecha" ? ImportStrecha(folder, out, options)
                           : ImportTumRgbd(folder, out, options);
}

}  // namespace vl
