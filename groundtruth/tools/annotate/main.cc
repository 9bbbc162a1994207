// vl-annotate: ground-truth tools for field recordings (docs/outputs.md): click
// detection and constant-pace ground truth, chalk-mark photo assignment,
// control-point alignment and trajectory export.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "groundtruth/annotate/align.h"
#include "groundtruth/annotate/audio.h"
#include "groundtruth/annotate/clicks.h"
#include "groundtruth/annotate/export.h"
#include "groundtruth/annotate/marks.h"
#include "groundtruth/annotate/pace.h"
#include "groundtruth/annotate/path.h"
#include "groundtruth/tools/annotate/bench.h"
#include "groundtruth/tools/annotate/interactive.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/thread_pool.h"
#include "localizer/base/tool_main.h"
#include "localizer/dataset/video_file.h"
#include "localizer/geometry/tum.h"
#include "localizer/model/model.h"

namespace vl::annotate {
namespace {

struct ClicksArgs {
  std::string video, out, landmarks, gt_out, times, path;
  double merge_s = 0.3;
  double height_m = 0.0;
  int first_landmark = 0;
  bool interactive = false;
};

void CheckClicksArgs(const ClicksArgs& a) {
  if (!a.landmarks.empty() && a.gt_out.empty()) {
    throw UsageError("--landmarks needs --gt-out GT.txt");
  }
  if (a.landmarks.empty() && !a.gt_out.empty()) {
    throw UsageError("--gt-out needs --landmarks LANDMARKS.csv");
  }
  if (!a.times.empty() && a.interactive) {
    throw UsageError("--times and --interactive exclude each other");
  }
}

// The clicks from --times, the interactive player or the audio track, with
// double presses merged (their count in `merged`).
std::vector<Click> CollectClicks(const ClicksArgs& a, int* merged) {
  ClickDetectorOptions detector;
  detector.merge_s = a.merge_s;
  detector.Check();
  std::vector<Click> clicks;
  if (!a.times.empty()) {
    clicks = MergeDoublePresses(ReadClickTimes(a.times), a.merge_s, merged);
  } else if (a.interactive) {
    clicks = MergeDoublePresses(RecordClicksInteractively(a.video), a.merge_s,
                                merged);
  } else {
    const AudioTrack audio = DecodeAudio(a.video);
    const ClickDetection detection = DetectClicks(audio, detector);
    if (detection.status == ClickStatus::kSilent) {
      throw FileError(a.video, "the audio track is silent");
    }
    if (detection.status == ClickStatus::kNoClicks) {
      throw FileError(a.video, "no clicks found in the audio track");
    }
    clicks = detection.clicks;
    *merged = detection.merged_presses;
  }
  if (clicks.empty()) throw Error("no clicks recorded");
  return clicks;
}

// Constant-pace ground truth between the landmarks the clicks mark, raised
// by --height-m.
PaceGroundTruth PaceGroundTruthOf(const ClicksArgs& a,
                                  const std::vector<Click>& clicks) {
  std::vector<double> times;
  for (const Click& c : clicks) times.push_back(c.t);
  PaceOptions pace;
  pace.first_landmark = a.first_landmark;
  return ClickGroundTruth(times, vl::ProbeVideoFile(a.video).frame_times,
                          a.landmarks, a.path, pace, a.height_m);
}

int RunClicks(const ClicksArgs& a) {
  CheckClicksArgs(a);
  int merged = 0;
  const std::vector<Click> clicks = CollectClicks(a, &merged);
  // Everything is computed before anything is written: a failure leaves no
  // partial outputs.
  std::optional<PaceGroundTruth> gt;
  if (!a.landmarks.empty()) gt = PaceGroundTruthOf(a, clicks);

  if (!a.out.empty()) {
    WriteClicksCsv(a.out, clicks);
  } else {
    std::fputs(ClicksCsv(clicks).c_str(), stdout);
  }
  if (gt)
    WriteTum(a.gt_out, gt->positions, ClickGroundTruthHeader(a.video, *gt));
  std::fprintf(stderr, "%zu clicks (%d double presses merged)", clicks.size(),
               merged);
  if (gt) {
    std::fprintf(stderr, "; %zu ground-truth positions, %zu missed clicks",
                 gt->positions.size(), gt->missed.size());
  }
  std::fprintf(stderr, "\n");
  return 0;
}

struct MarksArgs {
  std::string photos, path, out, contact_sheet;
  MarksOptions options;
  int threads = 0;
};

int RunMarks(const MarksArgs& a) {
  a.options.Check();
  const Polyline path = ReadPathCsv(a.path);
  ThreadPool pool(ResolveThreadCount(a.threads));
  bool by_exif = false;
  const std::vector<Photo> photos =
      LoadPhotos(a.photos, a.options, &by_exif, &pool);
  const MarksResult result = AssignMarks(photos, path, a.options);
  WriteMarksCsv(a.out, result);
  if (!a.contact_sheet.empty())
    WriteContactSheet(a.contact_sheet, photos, result);
  std::fprintf(stderr,
               "%zu photos ordered by %s: marks %d..%d, %d duplicates, %zu "
               "skipped marks\n",
               photos.size(),
               by_exif ? "EXIF time" : "file name (no EXIF times)",
               result.rows.front().mark, result.rows.back().mark,
               result.duplicates, result.skipped_marks.size());
  return 0;
}

struct AlignArgs {
  std::string points, origin, json, model, out, points_frame = "model";
  AlignOptions options;
};

int RunAlign(const AlignArgs& a) {
  if (a.json.empty() && a.model.empty())
    throw UsageError("give --json OUT.json or --model IN.vlm");
  if (!a.model.empty() && a.out.empty())
    throw UsageError("--model needs --out OUT.vlm");
  if (a.points_frame != "model" && a.points_frame != "world") {
    throw UsageError("--points-frame must be model or world");
  }
  std::optional<GeoPoint> origin;
  if (!a.origin.empty()) origin = ParseGeoPoint(a.origin);
  const std::vector<ControlPoint> points = ReadControlPoints(a.points);
  const Alignment alignment = AlignToGeo(points, origin, a.options);
  if (!alignment.ok) throw FileError(a.points, alignment.error);
  std::optional<Model> model;
  if (!a.model.empty()) {
    model = LoadModel(a.model);
    // Points picked in the model's current world frame compose with it.
    model->world_from_model =
        a.points_frame == "world"
            ? alignment.enu_from_model * model->world_from_model
            : alignment.enu_from_model;
    model->geo_origin = alignment.origin;
  }
  if (!a.json.empty()) WriteAlignJson(a.json, alignment);
  if (model) SaveModel(a.out, *model);
  std::fprintf(stderr,
               "%zu control points: scale %.6f, rms %.3f m, max %.3f m\n",
               points.size(), alignment.enu_from_model.scale, alignment.rms_m,
               *std::max_element(alignment.residuals_m.begin(),
                                 alignment.residuals_m.end()));
  return 0;
}

struct ExportArgs {
  std::string trajectory, origin, gpx, geojson, kml;
  ExportOptions options;
};

int RunExport(const ExportArgs& a) {
  if (a.gpx.empty() && a.geojson.empty() && a.kml.empty()) {
    throw UsageError("give at least one of --gpx, --geojson, --kml");
  }
  const GeoPoint origin = ParseGeoPoint(a.origin);
  ExportOptions options = a.options;
  if (options.name.empty()) options.name = a.trajectory;
  const Trajectory trajectory = ReadTum(a.trajectory);
  if (trajectory.empty()) throw FileError(a.trajectory, "no poses");
  if (!a.gpx.empty())
    ExportTrack(trajectory, origin, a.gpx, TrackFormat::kGpx, options);
  if (!a.geojson.empty()) {
    ExportTrack(trajectory, origin, a.geojson, TrackFormat::kGeoJson, options);
  }
  if (!a.kml.empty())
    ExportTrack(trajectory, origin, a.kml, TrackFormat::kKml, options);
  std::fprintf(stderr, "exported %zu positions\n", trajectory.size());
  return 0;
}

CLI::App* AddClicksCommand(CLI::App* app, ClicksArgs* clicks) {
  CLI::App* cmd = app->add_subcommand(
      "clicks", "Detect clicker presses in a video's audio track");
  cmd->add_option("VIDEO", clicks->video, "Video with an audio track")
      ->required();
  cmd->add_option("--out", clicks->out, "CLICKS.csv to write (default: print)");
  cmd->add_option("--landmarks", clicks->landmarks,
                  "Landmarks passed, in order (id,x,y,z or id,distance_m)");
  cmd->add_option("--gt-out", clicks->gt_out,
                  "Position-only TUM ground truth to write");
  cmd->add_option("--path", clicks->path,
                  "Walked path (x,y,z CSV) the landmarks are along");
  cmd->add_option("--times", clicks->times,
                  "Hand-made click times instead of the audio");
  cmd->add_option("--merge-s", clicks->merge_s,
                  "Merge presses closer than this (s)");
  cmd->add_option("--first-landmark", clicks->first_landmark,
                  "Landmark index of the first click");
  cmd->add_option("--height-m", clicks->height_m,
                  "Camera height above the path (m)");
  cmd->add_flag("--interactive", clicks->interactive,
                "Play the video; a key press per landmark");
  return cmd;
}

CLI::App* AddMarksCommand(CLI::App* app, MarksArgs* marks) {
  CLI::App* cmd = app->add_subcommand(
      "marks", "Assign chalk-mark photos to marks along a path");
  cmd->add_option("PHOTO_DIR", marks->photos, "Folder of photos")->required();
  cmd->add_option("--path", marks->path, "Path polyline CSV (x,y,z)")
      ->required();
  cmd->add_option("--spacing-m", marks->options.spacing_m, "Mark spacing (m)");
  cmd->add_option("--start-mark", marks->options.start_mark,
                  "Mark of the first photo");
  cmd->add_option("--skip", marks->options.skip,
                  "Marks without a photo, e.g. 3,7")
      ->delimiter(',');
  cmd->add_option("--out", marks->out, "MARKS.csv to write")->required();
  cmd->add_option("--contact-sheet", marks->contact_sheet,
                  "Labelled thumbnail sheet (PNG)");
  cmd->add_option("--threads", marks->threads,
                  "Worker threads (0 = all cores)");
  return cmd;
}

CLI::App* AddAlignCommand(CLI::App* app, AlignArgs* align) {
  CLI::App* cmd =
      app->add_subcommand("align", "Fit model -> ENU from control points");
  cmd->add_option("--points", align->points,
                  "CONTROL.csv (id,x,y,z,lat,lon,alt)")
      ->required();
  cmd->add_option("--origin", align->origin,
                  "ENU origin LAT,LON,ALT (default: points' mean)");
  cmd->add_option("--json", align->json, "Alignment JSON to write");
  cmd->add_option("--model", align->model, "Model to re-align (.vlm)");
  cmd->add_option("--out", align->out, "Re-aligned model to write (.vlm)");
  cmd->add_option(
      "--points-frame", align->points_frame,
      "x,y,z are in the model's own frame (model) or its current world frame");
  cmd->add_option("--warn-residual-m", align->options.warn_residual_m,
                  "Warn above this residual (m)");
  cmd->add_option("--huber-m", align->options.sim3.huber_m,
                  "Huber scale of the robust fit (m)");
  return cmd;
}

CLI::App* AddExportCommand(CLI::App* app, ExportArgs* exp) {
  CLI::App* cmd = app->add_subcommand(
      "export", "Write a TUM trajectory as GPX, GeoJSON or KML");
  cmd->add_option("TRAJ", exp->trajectory, "TUM trajectory (ENU metres)")
      ->required();
  cmd->add_option("--origin", exp->origin, "ENU origin LAT,LON,ALT")
      ->required();
  cmd->add_option("--gpx", exp->gpx, "GPX file to write");
  cmd->add_option("--geojson", exp->geojson, "GeoJSON file to write");
  cmd->add_option("--kml", exp->kml, "KML file to write");
  cmd->add_option("--epoch", exp->options.epoch_s,
                  "Unix time of t = 0 (GPX times)");
  cmd->add_option("--name", exp->options.name, "Track name");
  return cmd;
}

CLI::App* AddBenchCommand(CLI::App* app, BenchArgs* bench) {
  CLI::App* cmd = app->add_subcommand(
      "bench", "Score the annotation tools on a vl-synth dataset");
  cmd->add_option("--dataset", bench->dataset, "DIR/dataset.yaml from vl-synth")
      ->required();
  cmd->add_option("--threads", bench->threads,
                  "Worker threads (0 = all cores)");
  return cmd;
}

int Main(int argc, char** argv) {
  CLI::App app{
      "Ground-truth annotation: clicks, chalk marks, control-point alignment, "
      "export"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "info, warn or debug");
  ClicksArgs clicks;
  MarksArgs marks;
  AlignArgs align;
  ExportArgs exp;
  BenchArgs bench;
  const CLI::App* c = AddClicksCommand(&app, &clicks);
  const CLI::App* m = AddMarksCommand(&app, &marks);
  const CLI::App* al = AddAlignCommand(&app, &align);
  const CLI::App* e = AddExportCommand(&app, &exp);
  AddBenchCommand(&app, &bench);
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  SetLogLevel(log_level);
  if (c->parsed()) return RunClicks(clicks);
  if (m->parsed()) return RunMarks(marks);
  if (al->parsed()) return RunAlign(align);
  if (e->parsed()) return RunExport(exp);
  return RunBench(bench);
}

}  // namespace
}  // namespace vl::annotate

int main(int argc, char** argv) {
  return vl::RunTool("vl-annotate",
                     [&] { return vl::annotate::Main(argc, argv); });
}
