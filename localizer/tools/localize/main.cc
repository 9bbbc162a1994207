// vl-localize: camera poses of a query video against a localization model
// (docs/command_line.md; docs/realtime.md for real-time runs).
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "localizer/base/command_line.h"
#include "localizer/base/cpu_affinity.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/thread_pool.h"
#include "localizer/base/tool_main.h"
#include "localizer/features/sift.h"
#include "localizer/filter/pose_filter.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geo/lat_lon_argument.h"
#include "localizer/model/catalogue.h"
#include "localizer/model/model.h"
#include "localizer/pipeline/localizer.h"
#include "localizer/pipeline/overlay.h"
#include "localizer/pipeline/query.h"
#include "localizer/pipeline/run.h"

namespace {

// The command line, each flag bound to the option it sets.
struct Command {
  std::string model, catalogue, near, dataset, query, video, camera, overlay;
  std::string gate = vl::ToString(vl::FilterOptions{}.gate);
  std::string log_level = "warn";
  std::string format = "tum";  // Of the trajectory.
  vl::RunOutputPaths outputs;
  int threads = 0, cores = 0;
  bool model_camera = false;  // --model-camera.
  double fps = 0.0;
  bool realtime = false;
  std::string publish = vl::ToString(vl::RunOptions().publish);
  // Unset: the mode's preset (LocalizerOptions::ApplyMode).
  std::optional<double> match_scale;
  std::optional<double> match_pixels;
  std::optional<bool> predict_tracking;
  vl::LocalizerOptions options;
  vl::RunOptions run_options;

  bool from_dataset() const { return !dataset.empty() || !query.empty(); }
  vl::Pacing pacing() const {
    return realtime ? vl::Pacing::kRealtime : vl::Pacing::kOffline;
  }
};

void AddFlags(CLI::App* app, Command* c) {
  CLI::Option* model =
      app->add_option("--model", c->model, "Model file (.vlm)");
  CLI::Option* catalogue = app->add_option(
      "--catalogue", c->catalogue,
      "Catalogue folder (vl-catalogue): the model covering the query");
  model->excludes(catalogue);
  app->add_option("--near", c->near,
                  "LAT,LON of the query, to pick its model from --catalogue "
                  "(default: the query's first GPS fix)")
      ->needs(catalogue);
  app->add_option("--gate", c->gate,
                  "Filter gate: joint (6-D Mahalanobis) or per-component "
                  "(each of x, y, z, roll, pitch, yaw)")
      ->check(CLI::IsMember({"joint", "per-component"}))
      ->capture_default_str();
  app->add_option("--dataset", c->dataset, "dataset.yaml (with --query)");
  app->add_option("--query", c->query, "Query name in the dataset");
  app->add_option("--video", c->video, "Query video file or image folder");
  app->add_option("--camera", c->camera,
                  "camera.yaml of the query video (default: the model's "
                  "camera, refined by vl-build --refine-intrinsics)");
  app->add_flag("--model-camera", c->model_camera,
                "With --dataset: the model's camera (vl-build "
                "--refine-intrinsics's) instead of the dataset's camera.yaml");
  app->add_option("--out", c->outputs.trajectory,
                  "Trajectory to write (filtered poses)")
      ->required();
  app->add_option("--format", c->format,
                  "Trajectory format: tum, kitti (with OUT's .times.txt) or "
                  "vlnet (stills, by image name; docs/trajectory.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"tum", "kitti", "vlnet"}));
  app->add_option("--threads", c->threads,
                  "Worker threads (0 = one per CPU allowed, after --cores)")
      ->capture_default_str();
  app->add_option("--cores", c->cores,
                  "Pin the process to this many CPUs (0 = no pinning)")
      ->capture_default_str();
  app->add_option("--diagnostics", c->outputs.diagnostics, "Per-frame CSV");
  app->add_option("--timing", c->outputs.timing, "Timing summary (JSON)");
  app->add_option("--overlay", c->overlay, "Overlay video (.mp4)");
  app->add_option("--fps", c->fps,
                  "Frame rate of an image folder without times (0 = source's)")
      ->capture_default_str();
  app->add_option("--log-level", c->log_level, "warn | info | debug")
      ->capture_default_str();
}

void AddRealtimeFlags(CLI::App* app, Command* c) {
  vl::RunOptions& r = c->run_options;
  app->add_flag(
      "--realtime", c->realtime,
      "Frames arrive by the wall clock; matching runs asynchronously");
  app->add_option("--slowdown,--clock-scale", r.slowdown,
                  "Emulate a device this many times slower (>= 1, with "
                  "--realtime): the clock runs this many times faster")
      ->capture_default_str();
  app->add_option("--publish", c->publish,
                  "Pose a real-time run publishes: estimate (the frame's) or "
                  "predicted (to the publish time)")
      ->capture_default_str();
  app->add_option("--queue-frames", r.queue_frames,
                  "Real-time input queue, frames")
      ->capture_default_str();
  app->add_option("--drop-stale", r.drop_stale,
                  "A frame finding the queue full evicts the oldest queued "
                  "one (else it is dropped itself)")
      ->capture_default_str();
  app->add_option("--buffer-frames", c->options.buffer_frames,
                  "Most frames kept to carry late matches forward")
      ->capture_default_str();
  app->add_option("--carry-hop-s", c->options.carry_hop_s,
                  "Longest hop carrying late matches forward, video seconds")
      ->capture_default_str();
  app->add_option("--predict-tracking", c->predict_tracking,
                  "Seed tracking by the predicted pose (default: in real "
                  "time)");
}

void AddLocalizerFlags(CLI::App* app, Command* c) {
  vl::LocalizerOptions& o = c->options;
  app->add_option("--match-every", o.match_every,
                  "Match every N-th frame (deterministic mode)")
      ->capture_default_str();
  app->add_option("--match-scale", c->match_scale,
                  "Resize frames by this for matching, (0, 1] (default 1; "
                  "with --realtime, to --match-pixels)");
  app->add_option("--match-pixels", c->match_pixels,
                  "Resize frames to about this many pixels for matching (0: "
                  "by --match-scale; default 0, 120000 with --realtime, where "
                  "SIFT must keep up)");
  app->add_option("--seed", o.seed, "RANSAC seed")->capture_default_str();
  app->add_option("--max-features", o.sift.max_features,
                  "SIFT keypoints per frame")
      ->capture_default_str();
  app->add_option("--rematch-lost", o.rematch_lost_fraction,
                  "Also match a frame on which tracking lost more than this "
                  "fraction of its points (deterministic mode; 1: never)")
      ->capture_default_str();
  app->add_option("--max-tracked", o.max_tracked,
                  "Most points tracked from frame to frame")
      ->capture_default_str();
  app->add_option("--klt-window", o.tracker.window_px,
                  "Lucas-Kanade window side, pixels (odd)")
      ->capture_default_str();
}

// The checks CLI11 cannot make, then the settings every run needs before its
// query is read.
void CheckAndPrepare(Command* c) {
  const bool from_video = !c->video.empty() || !c->camera.empty();
  if (c->from_dataset() == from_video ||
      (c->from_dataset() && (c->dataset.empty() || c->query.empty())) ||
      (from_video && c->video.empty())) {
    throw vl::UsageError(
        "give either --dataset and --query, or --video (and --camera; "
        "without it, the model's camera)");
  }
  if (c->model.empty() == c->catalogue.empty())
    throw vl::UsageError("give either --model or --catalogue");
  if (c->model_camera && !c->from_dataset()) {
    throw vl::UsageError(
        "--model-camera goes with --dataset (with --video, "
        "leave out --camera instead)");
  }
  if (c->threads < 0) throw vl::UsageError("--threads must be >= 0");
  if (c->cores < 0) throw vl::UsageError("--cores must be >= 0");
  if (!c->realtime && c->run_options.slowdown != 1.0) {
    throw vl::UsageError("--slowdown needs --realtime");
  }
  vl::SetLogLevel(c->log_level);
  // Before any thread starts, so that every one inherits the budget.
  if (c->cores > 0) vl::PinToFirstCpus(c->cores);
  c->run_options.ApplyMode(c->pacing());
  c->run_options.publish = vl::ParsePublish(c->publish);
  c->run_options.Check();
  for (const std::filesystem::path& path :
       {c->outputs.trajectory, c->outputs.diagnostics, c->outputs.timing,
        std::filesystem::path(c->overlay)}) {
    if (path.empty()) continue;
    vl::EnsureWritableDirectory(std::filesystem::absolute(path).parent_path());
  }
}

// The query, with --fps applied, the mode's preset in `c->options` and the
// trajectory's format and frame names in `c->outputs`.
vl::Query ResolveQuery(Command* c) {
  vl::Query query = c->from_dataset() ? vl::DatasetQuery(c->dataset, c->query)
                                      : vl::VideoQuery(c->video, c->camera);
  if (c->fps < 0) throw vl::UsageError("--fps must be >= 0");
  if (c->fps > 0) query.source_options.fps = c->fps;
  c->options.ApplyMode(c->pacing(), query.kind);
  if (c->match_scale) {
    // A scale given is the scale used, unless a pixel count is given too.
    c->options.match_scale = *c->match_scale;
    c->options.match_pixels = 0.0;
  }
  if (c->match_pixels) c->options.match_pixels = *c->match_pixels;
  c->options.filter.gate = vl::ParseFilterGate(c->gate);
  if (c->predict_tracking) c->options.predict_tracking = *c->predict_tracking;
  c->options.Check();
  c->outputs.trajectory_format = vl::ParseTrajectoryFormat(c->format);
  c->outputs.frame_names = vl::QueryFrameNames(query);
  if (c->outputs.trajectory_format ==
          vl::TrajectoryFormat::kVisualLocalization &&
      c->outputs.frame_names.empty()) {
    throw vl::UsageError(
        "--format vlnet names each pose by its image file: the query must be "
        "an image folder");
  }
  return query;
}

// Where the query is, to pick its model from a catalogue: --near, else the
// first fix of the dataset query's GPS track.
vl::GeoPoint QueryPosition(const Command& c, const vl::Query& query) {
  if (!c.near.empty()) return vl::ParseLatLon(c.near, "--near", false).point;
  if (query.gps.empty()) {
    throw vl::UsageError(
        "--catalogue: give --near LAT,LON (the query has no GPS track)");
  }
  const vl::GpxTrack track = vl::ReadGpx(query.gps);
  if (track.points.empty())
    throw vl::FileError(query.gps.string(), "GPS track without a fix");
  return track.points.front().position;
}

// The model: --model's file, or the catalogue's model covering the query
// (c->model set to its file, for the messages).
vl::Model LoadChosenModel(Command* c, const vl::Query& query) {
  if (c->catalogue.empty()) return vl::LoadModel(c->model);
  if (!std::filesystem::is_directory(c->catalogue))
    throw vl::FileError(c->catalogue, "no such catalogue folder");
  const vl::ModelCatalogue catalogue(c->catalogue);
  const vl::CatalogueMatch match =
      vl::ChooseModel(catalogue, QueryPosition(*c, query));
  std::cout << "vl-localize: model '" << match.entry.name << "' of "
            << c->catalogue << " (" << match.distance_m
            << " m from its area)\n";
  c->model = match.entry.file.string();
  return vl::LoadCataloguedModel(match.entry);
}

int Localize(Command* c) {
  CheckAndPrepare(c);
  vl::Query query = ResolveQuery(c);
  const vl::Model model = LoadChosenModel(c, query);
  if (c->model_camera) query.camera = vl::Camera();
  if (vl::NeedsModelCamera(query)) {
    vl::TakeModelCamera(model.camera, c->model, &query);
  }
  const std::unique_ptr<vl::FrameSource> source = vl::OpenQuery(query);
  vl::ThreadPool pool(vl::ResolveThreadCount(c->threads));
  // Parallelism comes from vl's pool (SIFT tiles, index queries) and the
  // real-time split (matching worker beside tracking); OpenCV's own threads
  // on top would only oversubscribe the cores, ignoring --threads.
  vl::SetOpenCvThreads(1);
  vl::Localizer localizer(model, query.camera, c->options, &pool);
  std::optional<vl::OverlayWriter> overlay;
  if (!c->overlay.empty()) {
    overlay.emplace(c->overlay, query.camera, source->fps());
  }
  const vl::RunSummary run = vl::RunLocalizer(
      *source, localizer, c->run_options, vl::ConsoleProgress(),
      [&](const vl::Frame& frame, const vl::FrameResult& result) {
        if (overlay) overlay->Add(frame, result, localizer);
      });
  vl::WriteRunOutputs(
      run, c->outputs,
      "vl-localize " + c->model + " " + query.source + ": world_from_cam");
  if (overlay) overlay->Commit();
  const std::size_t with_pose = vl::FilteredTrajectory(run).size();
  std::cout << "vl-localize: " << c->outputs.trajectory.string() << ": "
            << with_pose << "/" << run.frames.size() << " frames with a pose ("
            << vl::FramesWithRawPose(run) << " PnP), "
            << (run.wall_s > 0 ? with_pose / run.wall_s : 0.0) << " poses/s, "
            << run.wall_s << " s\n";
  if (with_pose == 0) {
    throw vl::Error("no frame of " + query.source + " localized against " +
                    c->model);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-localize", [&]() -> int {
    CLI::App app{"Localizes a query video (or stills) against a model (.vlm)."};
    Command command;
    AddFlags(&app, &command);
    AddRealtimeFlags(&app, &command);
    AddLocalizerFlags(&app, &command);
    if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
      return *exit_code;
    }
    return Localize(&command);
  });
}
