// vl-synth-check: issue 2's "done when" check. Runs COLMAP's own pipeline on
// every Nth survey frame of a synthetic dataset, Sim3-aligns the registered
// camera centres to the survey ground truth and prints the error.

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

int Main(int argc, char** argv) {
  CLI::App app{
      "Runs COLMAP on every Nth survey frame and reports the "
      "Sim3-aligned camera-centre error against the ground truth."};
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
  app.add_option("--dataset", dataset, "dataset.yaml")->required();
  app.add_option("--step", step, "Use every Nth survey frame")
      ->check(CLI::PositiveNumber);
  app.add_option("--work", work,
                 "Working folder (default: <dataset>/synth_check)");
  app.add_option("--threads", threads, "COLMAP threads (0 = all cores)");
  app.add_option("--max-features", max_features,
                 "SIFT features per image (COLMAP's default 8192 is slow on a "
                 "CPU)")
      ->check(CLI::PositiveNumber);
  app.add_option("--overlap", overlap,
                 "Sequential matcher: neighbours matched per image")
      ->check(CLI::PositiveNumber);
  app.add_option("--quadratic-overlap", quadratic_overlap,
                 "Sequential matcher: also match neighbours 2^k apart")
      ->capture_default_str();
  // Unset: COLMAP's defaults, then the other settings in turn while the
  // model misses the target (see `attempts`).
  app.add_option("--init-max-forward-motion", init_max_forward_motion,
                 "Mapper: largest |t_z| of an initial pair's unit baseline "
                 "(default: 0.95, then 1.0, 0.95 and 0.95 on retries)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--init-min-tri-angle", init_min_tri_angle,
                 "Mapper: smallest median triangulation angle of an initial "
                 "pair, degrees (default: 16, then 2, 8 and 16 with seed 1 on "
                 "retries)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--mapper-only", mapper_only,
               "Reuse the images and database of an earlier run in --work; "
               "run only the mapper (to compare mapper options)");
  app.add_option("--target-m", target_m,
                 "Median error to pass, metres; exit 3 above it");
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }

  const vl::DatasetManifest manifest = vl::ReadDatasetManifest(dataset);
  const vl::Camera camera = vl::ReadCameraYaml(manifest.camera);
  const vl::Trajectory gt = vl::ReadTum(manifest.survey.ground_truth);
  const fs::path dir = work.empty()
                           ? manifest.file.parent_path() / "synth_check"
                           : fs::path(work);
  const fs::path log = dir / "colmap.log";
  if (!mapper_only) {
    fs::remove_all(dir);
    fs::create_directories(dir / "images");
  } else if (!fs::exists(dir / "database.db")) {
    throw vl::FileError((dir / "database.db").string(),
                        "--mapper-only needs the database of an earlier run");
  }

  std::map<std::string, int> frame_of_name;
  if (mapper_only) {
    for (const auto& entry : fs::directory_iterator(dir / "images")) {
      const std::string name = entry.path().filename().string();
      int index = -1;
      if (std::sscanf(name.c_str(), "frame_%d.png", &index) == 1) {
        frame_of_name[name] = index;
      }
    }
    std::printf("reusing %zu frames in %s\n", frame_of_name.size(),
                dir.string().c_str());
  } else {
    vl::FrameSourceOptions source_options;
    source_options.times = manifest.survey.times;
    source_options.fps = manifest.survey.fps;
    const std::unique_ptr<vl::FrameSource> video =
        vl::OpenFrameSource(manifest.survey.video.string(), source_options);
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
    std::printf("extracted %zu frames (every %d)\n", frame_of_name.size(),
                step);
  }

  const int nthreads = vl::ResolveThreadCount(threads);
  const fs::path db = dir / "database.db";
  if (!mapper_only) {
    vl::ColmapFeatureExtractorOptions extract;
    extract.database_path = db;
    extract.image_path = dir / "images";
    extract.camera = vl::ToColmapCamera(camera);
    extract.num_threads = nthreads;
    extract.max_num_features = max_features;
    RunColmapStage(vl::ColmapFeatureExtractorArgs(extract), log);
    vl::ColmapSequentialMatcherOptions match;
    match.database_path = db;
    match.num_threads = nthreads;
    match.overlap = overlap;
    match.quadratic_overlap = quadratic_overlap;
    RunColmapStage(vl::ColmapSequentialMatcherArgs(match), log);
  }
  // COLMAP's initial-pair defaults first, then the settings for a walk that
  // looks straight ahead (forward-motion pairs allowed, narrow baselines),
  // each checked against the ground truth: on the 15 m quick street the walk
  // settings pick a poor initial pair (1.0 m median), on the 60 m street the
  // defaults register every frame into a distorted model (6.5 m). The
  // ground truth is consistent with the images if one of COLMAP's
  // reconstructions matches it; every attempt's figure is printed. COLMAP's
  // threaded runs differ from run to run, and on the quick street the
  // defaults also gave a bent model once (0.43 m, with the walk settings
  // at 0.94 m), so vl-build's 8 deg and the defaults with another seed
  // follow. Explicit flags: that one try.
  struct Attempt {
    double forward_motion;
    double tri_angle_deg;
    int seed;  // COLMAP's --random_seed.
  };
  std::vector<Attempt> attempts = {
      {0.95, 16.0, 0}, {1.0, 2.0, 0}, {0.95, 8.0, 0}, {0.95, 16.0, 1}};
  if (init_max_forward_motion || init_min_tri_angle) {
    attempts = {{init_max_forward_motion.value_or(0.95),
                 init_min_tri_angle.value_or(16.0), 0}};
  }
  bool pass = false;
  for (const Attempt& attempt : attempts) {
    fs::remove_all(dir / "sparse");
    fs::remove_all(dir / "txt");
    fs::create_directories(dir / "sparse");
    fs::create_directories(dir / "txt");
    std::printf(
        "mapper: init_max_forward_motion %.2f, init_min_tri_angle %.1f, "
        "seed %d\n",
        attempt.forward_motion, attempt.tri_angle_deg, attempt.seed);
    vl::ColmapMapperCommand mapper;
    mapper.database_path = db;
    mapper.image_path = dir / "images";
    mapper.output_path = dir / "sparse";
    mapper.random_seed = static_cast<unsigned>(attempt.seed);
    mapper.num_threads = nthreads;
    mapper.init_max_forward_motion = attempt.forward_motion;
    mapper.init_min_tri_angle = attempt.tri_angle_deg;
    RunColmapStage(vl::ColmapMapperArgs(mapper), log);

    // The mapper may split the sequence; list every sub-model (frame range,
    // frames shared with the largest: a merge needs >= 3 shared) and keep
    // the largest.
    std::vector<std::pair<std::string, std::map<std::string, Eigen::Vector3d>>>
        models;
    for (const auto& entry : fs::directory_iterator(dir / "sparse")) {
      if (!entry.is_directory()) continue;
      const fs::path txt = dir / "txt" / entry.path().filename();
      fs::create_directories(txt);
      RunColmapStage(vl::ColmapModelToTextArgs(entry.path(), txt), log);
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
          "sub-model %s: %zu frames (%d..%d), %d shared with the "
          "largest\n",
          id.c_str(), centres.size(),
          centres.empty() ? -1 : frame_of_name.at(centres.begin()->first),
          centres.empty() ? -1 : frame_of_name.at(centres.rbegin()->first),
          shared);
    }
    const std::optional<double> median =
        CentreError(largest, frame_of_name, gt, frame_of_name.size());
    pass = median && *median < target_m;
    if (median) {
      std::printf("%s: median %.4f m %s target %.3f m\n",
                  pass ? "PASS" : "FAIL", *median, pass ? "<" : ">=", target_m);
    }
    if (pass) break;
  }
  return pass ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-synth-check", [&] { return Main(argc, argv); });
}
