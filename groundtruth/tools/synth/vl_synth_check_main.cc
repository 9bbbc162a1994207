// vl-synth-check: checks a synthetic dataset's ground truth against COLMAP.
// Runs COLMAP's own pipeline on every Nth survey frame, Sim3-aligns the
// registered camera centres to the survey ground truth and prints the error;
// exits 3 when the median misses --target-m.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/base/stats.h"
#include "localizer/base/thread_pool.h"
#include "localizer/base/tool_main.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/similarity.h"
#include "localizer/geometry/tum.h"
#include "localizer/sfm/colmap_commands.h"
#include "localizer/sfm/colmap_database.h"
#include "localizer/sfm/colmap_model.h"

namespace {

namespace fs = std::filesystem;

// Runs one COLMAP command, its output appended to `log`.
void RunColmapStage(const std::vector<std::string>& args, const fs::path& log) {
  std::fprintf(stderr, "vl-synth-check: colmap %s\n", args.front().c_str());
  const vl::ColmapRunResult r = vl::RunColmap("colmap", args, log, true);
  if (!r.ok) throw vl::FileError(log.string(), r.error);
}

// Camera centres by image name from a COLMAP text model's images.txt.
std::map<std::string, Eigen::Vector3d> ReadCentres(const fs::path& images_txt) {
  std::map<std::string, Eigen::Vector3d> centres;
  for (const auto& [name, world_from_cam] :
       vl::ReadColmapImagesTxt(images_txt)) {
    centres[name] = world_from_cam.translation;
  }
  return centres;
}

// Sim3-aligns a model's camera centres to the ground truth and prints the
// error; the median, or nothing when the centres cannot be aligned.
std::optional<double> CentreError(
    const std::map<std::string, Eigen::Vector3d>& centres,
    const std::map<std::string, int>& frame_of_name, const vl::Trajectory& gt,
    std::size_t selected) {
  if (centres.size() < 3) {
    std::printf("registered %zu/%zu frames: too few to align\n", centres.size(),
                selected);
    return std::nullopt;
  }
  std::vector<Eigen::Vector3d> src, dst;
  for (const auto& [name, centre] : centres) {
    const int index = frame_of_name.at(name);
    if (index >= static_cast<int>(gt.size())) continue;
    src.push_back(centre);
    dst.push_back(gt[index].world_from_cam.translation);
  }
  vl::Sim3Options sim3;
  sim3.robust = false;  // Report the plain least-squares fit.
  // A straight walk's centres are nearly collinear (ratio ~1e-3 on the 60 m
  // street): the rotation about their line is then weakly fixed, but the
  // centre residuals this check reports barely depend on it.
  sim3.collinear_ratio = 1e-4;
  const vl::Sim3Result fit = vl::EstimateSim3(src, dst, sim3);
  if (!fit.ok()) {
    std::printf("registered %zu/%zu frames: Sim3 alignment failed: %s\n",
                centres.size(), selected, fit.message.c_str());
    return std::nullopt;
  }
  const vl::SummaryStats err = vl::Summarize(fit.residuals_m);
  std::printf(
      "registered %zu/%zu frames; camera-centre error after Sim3 (scale %.4f): "
      "median %.4f m, p90 %.4f m, max %.4f m, rms %.4f m\n",
      centres.size(), selected, fit.dst_from_src.scale, err.median, err.p90,
      err.max, fit.rms_m);
  return err.median;
}

struct CheckArgs {
  std::string dataset;
  std::string work;
  int step = 10;
  int threads = 0;
  double target_m = 0.05;
  int max_features = 4096;
  int overlap = 5;
  bool quadratic_overlap = true;
  std::optional<double> init_max_forward_motion;
  std::optional<double> init_min_tri_angle;
  bool mapper_only = false;
};

void AddFlags(CLI::App* app, CheckArgs* a) {
  app->add_option("--dataset", a->dataset, "dataset.yaml")->required();
  app->add_option("--step", a->step, "Use every Nth survey frame")
      ->check(CLI::PositiveNumber);
  app->add_option("--work", a->work,
                  "Working folder (default: <dataset>/synth_check)");
  app->add_option("--threads", a->threads, "COLMAP threads (0 = all cores)");
  app->add_option("--max-features", a->max_features,
                  "SIFT features per image (COLMAP's default 8192 is slow on a "
                  "CPU)")
      ->check(CLI::PositiveNumber);
  app->add_option("--overlap", a->overlap,
                  "Sequential matcher: neighbours matched per image")
      ->check(CLI::PositiveNumber);
  app->add_option("--quadratic-overlap", a->quadratic_overlap,
                  "Sequential matcher: also match neighbours 2^k apart")
      ->capture_default_str();
  // Unset: COLMAP's defaults, then the other settings in turn while the
  // model misses the target (see MapperAttempts).
  app->add_option("--init-max-forward-motion", a->init_max_forward_motion,
                  "Mapper: largest |t_z| of an initial pair's unit baseline "
                  "(default: 0.95, then 1.0, 0.95 and 0.95 on retries)")
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--init-min-tri-angle", a->init_min_tri_angle,
                  "Mapper: smallest median triangulation angle of an initial "
                  "pair, degrees (default: 16, then 2, 8 and 16 with seed 1 on "
                  "retries)")
      ->check(CLI::PositiveNumber);
  app->add_flag("--mapper-only", a->mapper_only,
                "Reuse the images and database of an earlier run in --work; "
                "run only the mapper (to compare mapper options)");
  app->add_option("--target-m", a->target_m,
                  "Median error to pass, metres; exit 3 above it");
}

// The working folder and what runs in it.
struct Work {
  fs::path dir;
  fs::path log;
  fs::path db;
  int threads = 1;
};

// The frames of an earlier run's images folder, by file name.
std::map<std::string, int> ReusedFrames(const fs::path& dir) {
  std::map<std::string, int> frame_of_name;
  for (const auto& entry : fs::directory_iterator(dir / "images")) {
    const std::string name = entry.path().filename().string();
    int index = -1;
    if (std::sscanf(name.c_str(), "frame_%d.png", &index) == 1) {
      frame_of_name[name] = index;
    }
  }
  std::printf("reusing %zu frames in %s\n", frame_of_name.size(),
              dir.string().c_str());
  return frame_of_name;
}

// Every `step`-th survey frame written to DIR/images, by file name.
std::map<std::string, int> ExtractFrames(const vl::DatasetManifest& manifest,
                                         int step, const fs::path& dir) {
  vl::FrameSourceOptions source_options;
  source_options.times = manifest.survey.times;
  source_options.fps = manifest.survey.fps;
  const std::unique_ptr<vl::FrameSource> video =
      vl::OpenFrameSource(manifest.survey.video.string(), source_options);
  std::map<std::string, int> frame_of_name;
  while (std::optional<vl::Frame> frame = video->Next()) {
    const int i = frame->index;
    if (i % step != 0) continue;
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", i);
    if (!cv::imwrite((dir / "images" / name).string(),
                     vl::AsMat(frame->image))) {
      throw vl::FileError((dir / "images" / name).string(), "cannot write");
    }
    frame_of_name[name] = i;
  }
  std::printf("extracted %zu frames (every %d)\n", frame_of_name.size(), step);
  return frame_of_name;
}

// COLMAP's features and sequential matching into the work folder's database.
void ExtractAndMatch(const CheckArgs& a, const vl::Camera& camera,
                     const Work& work) {
  vl::ColmapFeatureExtractorOptions extract;
  extract.database_path = work.db;
  extract.image_path = work.dir / "images";
  extract.camera = vl::ToColmapCamera(camera);
  extract.num_threads = work.threads;
  extract.max_num_features = a.max_features;
  RunColmapStage(vl::ColmapFeatureExtractorArgs(extract), work.log);
  vl::ColmapSequentialMatcherOptions match;
  match.database_path = work.db;
  match.num_threads = work.threads;
  match.overlap = a.overlap;
  match.quadratic_overlap = a.quadratic_overlap;
  RunColmapStage(vl::ColmapSequentialMatcherArgs(match), work.log);
}

struct Attempt {
  double forward_motion;
  double tri_angle_deg;
  int seed;  // COLMAP's --random_seed.
};

// COLMAP's initial-pair defaults first, then the settings for a walk that
// looks straight ahead (forward-motion pairs allowed, narrow baselines), each
// checked against the ground truth: on the 15 m quick street the walk
// settings pick a poor initial pair (1.0 m median), on the 60 m street the
// defaults register every frame into a distorted model (6.5 m). The ground
// truth is consistent with the images if one of COLMAP's reconstructions
// matches it; every attempt's figure is printed. COLMAP's threaded runs
// differ from run to run, and on the quick street the defaults also gave a
// bent model once (0.43 m, with the walk settings at 0.94 m), so vl-build's
// 8 deg and the defaults with another seed follow. Explicit flags: that one
// try.
std::vector<Attempt> MapperAttempts(const CheckArgs& a) {
  if (a.init_max_forward_motion || a.init_min_tri_angle) {
    return {{a.init_max_forward_motion.value_or(0.95),
             a.init_min_tri_angle.value_or(16.0), 0}};
  }
  return {{0.95, 16.0, 0}, {1.0, 2.0, 0}, {0.95, 8.0, 0}, {0.95, 16.0, 1}};
}

// The mapper's sub-models (the mapper may split the sequence), each listed
// with its frame range and the frames it shares with the largest (a merge
// needs >= 3 shared); the largest's camera centres.
std::map<std::string, Eigen::Vector3d> LargestSubModel(
    const Work& work, const std::map<std::string, int>& frame_of_name) {
  std::vector<std::pair<std::string, std::map<std::string, Eigen::Vector3d>>>
      models;
  for (const auto& entry : fs::directory_iterator(work.dir / "sparse")) {
    if (!entry.is_directory()) continue;
    const fs::path txt = work.dir / "txt" / entry.path().filename();
    fs::create_directories(txt);
    RunColmapStage(vl::ColmapModelToTextArgs(entry.path(), txt), work.log);
    models.emplace_back(entry.path().filename().string(),
                        ReadCentres(txt / "images.txt"));
  }
  std::sort(models.begin(), models.end(), [](const auto& a, const auto& b) {
    return a.second.size() > b.second.size();
  });
  std::map<std::string, Eigen::Vector3d> largest;
  if (!models.empty()) largest = models.front().second;
  for (const auto& [id, centres] : models) {
    int shared = 0;
    for (const auto& entry : centres) shared += largest.count(entry.first);
    std::printf(
        "sub-model %s: %zu frames (%d..%d), %d shared with the largest\n",
        id.c_str(), centres.size(),
        centres.empty() ? -1 : frame_of_name.at(centres.begin()->first),
        centres.empty() ? -1 : frame_of_name.at(centres.rbegin()->first),
        shared);
  }
  return largest;
}

// One mapper run; the median camera-centre error of its largest sub-model.
std::optional<double> MapAndScore(
    const Attempt& attempt, const Work& work,
    const std::map<std::string, int>& frame_of_name, const vl::Trajectory& gt) {
  fs::remove_all(work.dir / "sparse");
  fs::remove_all(work.dir / "txt");
  fs::create_directories(work.dir / "sparse");
  fs::create_directories(work.dir / "txt");
  std::printf(
      "mapper: init_max_forward_motion %.2f, init_min_tri_angle %.1f, "
      "seed %d\n",
      attempt.forward_motion, attempt.tri_angle_deg, attempt.seed);
  vl::ColmapMapperCommand mapper;
  mapper.database_path = work.db;
  mapper.image_path = work.dir / "images";
  mapper.output_path = work.dir / "sparse";
  mapper.random_seed = static_cast<unsigned>(attempt.seed);
  mapper.num_threads = work.threads;
  mapper.init_max_forward_motion = attempt.forward_motion;
  mapper.init_min_tri_angle = attempt.tri_angle_deg;
  RunColmapStage(vl::ColmapMapperArgs(mapper), work.log);
  return CentreError(LargestSubModel(work, frame_of_name), frame_of_name, gt,
                     frame_of_name.size());
}

int Main(int argc, char** argv) {
  CLI::App app{
      "Runs COLMAP on every Nth survey frame and reports the "
      "Sim3-aligned camera-centre error against the ground truth."};
  CheckArgs a;
  AddFlags(&app, &a);
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  const vl::DatasetManifest manifest = vl::ReadDatasetManifest(a.dataset);
  const vl::Camera camera = vl::ReadCameraYaml(manifest.camera);
  const vl::Trajectory gt = vl::ReadTum(manifest.survey.ground_truth);
  Work work;
  work.dir = a.work.empty() ? manifest.file.parent_path() / "synth_check"
                            : fs::path(a.work);
  work.log = work.dir / "colmap.log";
  work.db = work.dir / "database.db";
  work.threads = vl::ResolveThreadCount(a.threads);
  if (!a.mapper_only) {
    fs::remove_all(work.dir);
    fs::create_directories(work.dir / "images");
  } else if (!fs::exists(work.db)) {
    throw vl::FileError(work.db.string(),
                        "--mapper-only needs the database of an earlier run");
  }
  const std::map<std::string, int> frame_of_name =
      a.mapper_only ? ReusedFrames(work.dir)
                    : ExtractFrames(manifest, a.step, work.dir);
  if (!a.mapper_only) ExtractAndMatch(a, camera, work);
  for (const Attempt& attempt : MapperAttempts(a)) {
    const std::optional<double> median =
        MapAndScore(attempt, work, frame_of_name, gt);
    const bool pass = median && *median < a.target_m;
    if (median) {
      std::printf("%s: median %.4f m %s target %.3f m\n",
                  pass ? "PASS" : "FAIL", *median,
                  pass ? "<" : ">=", a.target_m);
    }
    if (pass) return 0;
  }
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-synth-check", [&] { return Main(argc, argv); });
}
