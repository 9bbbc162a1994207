// vl-data import kitti|strecha|tum ROOT [SEQUENCE] --out DIR: converts a real
// dataset with ground truth into vl's layout (dataset.yaml, camera.yaml,
// image-folder sequences, TUM ground truth). vl-data import video
// SURVEY_VIDEO --out DIR ...: a user's own recordings as a dataset.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "evaluation/importers/importers.h"
#include "evaluation/importers/video_import.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/tool_main.h"

namespace {

struct Flags {
  std::string kind, root, sequence, out;
  std::string survey_range;               // "A:B"; with one --query C:D.
  std::vector<std::string> queries;       // video: NAME=VIDEO; else one C:D.
  std::vector<std::string> ground_truth;  // video: NAME=TUM.
  std::string camera;
  std::string log_level = "warn";
  vl::ImportOptions options;  // The options set by flags directly.
  vl::VideoImportOptions video;
};

void AddVideoFlags(CLI::App* import, Flags* f) {
  vl::VideoImportOptions& v = f->video;
  import->add_option("--gpx", v.gpx, "video: the survey's GPS track (GPX)")
      ->check(CLI::ExistingFile);
  import
      ->add_option("--calibration", v.calibration,
                   "video: calibration video or photo folder of --board "
                   "(instead of --camera)")
      ->check(CLI::ExistingPath);
  import->add_option("--board", v.board,
                     "video: the calibration board, as vl-calibrate's");
  import->add_option("--ground-truth", f->ground_truth,
                     "video: NAME=TUM, a reference trajectory of the survey "
                     "or a query (on its video's clock) as its ground truth");
  import
      ->add_option("--landmarks", v.landmarks,
                   "video: landmarks passed (id,x,y,z or id,distance_m), "
                   "clicked on the survey's audio track")
      ->check(CLI::ExistingFile);
  import
      ->add_option("--height-m", v.height_m,
                   "video: camera height above the landmarks' points, metres")
      ->capture_default_str();
  import->add_option("--marks", v.marks, "video: chalk-mark photo folder")
      ->check(CLI::ExistingDirectory);
  import
      ->add_option("--path", v.path,
                   "video: the walked path (x,y,z CSV) the marks, and "
                   "landmarks given as distances, lie along")
      ->check(CLI::ExistingFile);
  import
      ->add_option("--spacing-m", v.mark_spacing_m,
                   "video: chalk-mark spacing, metres")
      ->capture_default_str();
  import
      ->add_option("--rolling-shutter-s", v.rolling_shutter_s,
                   "video: the sensor's rolling-shutter read-out, first row "
                   "to last, seconds (0: global shutter)")
      ->capture_default_str();
}

void AddFlags(CLI::App* app, Flags* f) {
  CLI::App* import = app->add_subcommand(
      "import",
      "Imports a real dataset: kitti ROOT [SEQUENCE] (KITTI odometry, default "
      "sequence 07), strecha ROOT [SET] (a Strecha multi-view set, ROOT/SET "
      "or ROOT itself), tum ROOT [SEQUENCE] (a TUM RGB-D sequence folder, "
      "ROOT/SEQUENCE or ROOT itself), video SURVEY_VIDEO (your own "
      "recordings).");
  import->add_option("kind", f->kind, "kitti, strecha, tum or video")
      ->required()
      ->check(CLI::IsMember({"kitti", "strecha", "tum", "video"}));
  import->add_option("root", f->root, "Dataset root folder, or survey video")
      ->required()
      ->check(CLI::ExistingPath);
  import->add_option("sequence", f->sequence, "Sequence or set inside ROOT");
  import->add_option("--out", f->out, "Output folder")->required();
  import->add_option(
      "--survey", f->survey_range,
      "Survey frames A:B (frames A to B-1); with --query. Default: even frames "
      "(kitti, tum)");
  import->add_option("--query", f->queries,
                     "video: a query video NAME=VIDEO (repeatable); kitti, "
                     "tum: query frames C:D, with --survey (default: odd "
                     "frames)");
  import
      ->add_option("--max-size", f->options.max_size,
                   "strecha: downscale so the longest side is at most N pixels "
                   "(0: keep)")
      ->check(CLI::NonNegativeNumber);
  import
      ->add_option("--tolerance", f->options.association_tolerance_s,
                   "tum: largest image/ground-truth time gap, seconds")
      ->check(CLI::PositiveNumber);
  import
      ->add_option("--camera", f->camera,
                   "tum: camera.yaml to use instead of known intrinsics; "
                   "video: the camera")
      ->check(CLI::ExistingFile);
  AddVideoFlags(import, f);
  import->add_flag("--copy", f->options.copy,
                   "Copy images (video: videos, photos) instead of symlinking "
                   "them");
  import->add_flag("--force", f->options.force,
                   "Replace the image folders of an earlier import");
  app->add_option("--log-level", f->log_level, "warn, info or debug");
}

// The import options the flags give.
vl::ImportOptions ImportOptionsOf(const Flags& f) {
  if (f.queries.size() > 1) {
    throw vl::UsageError("give one --query C:D with --survey A:B");
  }
  if (f.survey_range.empty() != f.queries.empty()) {
    throw vl::UsageError("give --survey and --query together");
  }
  vl::ImportOptions options = f.options;
  if (!f.survey_range.empty()) {
    options.survey = vl::ParseFrameRange(f.survey_range);
    options.query = vl::ParseFrameRange(f.queries.front());
  }
  options.camera = f.camera;
  options.progress = vl::ConsoleProgress();
  return options;
}

vl::VideoImportOptions VideoOptionsOf(const Flags& f) {
  if (!f.sequence.empty() || !f.survey_range.empty()) {
    throw vl::UsageError("import video takes one survey video, no --survey");
  }
  vl::VideoImportOptions options = f.video;
  for (const std::string& q : f.queries) {
    options.queries.push_back(vl::ParseQueryVideo(q));
  }
  for (const std::string& g : f.ground_truth) {
    options.ground_truth.push_back(vl::ParseGroundTruth(g));
  }
  options.camera = f.camera;
  options.copy = f.options.copy;
  options.force = f.options.force;
  options.progress = vl::ConsoleProgress();
  return options;
}

int Main(int argc, char** argv) {
  CLI::App app{"Dataset utilities."};
  app.require_subcommand(1);
  Flags flags;
  AddFlags(&app, &flags);
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  vl::SetLogLevel(flags.log_level);
  const vl::ImportResult result =
      flags.kind == "video"
          ? vl::ImportVideo(flags.root, flags.out, VideoOptionsOf(flags))
          : vl::ImportDataset(flags.kind, flags.root, flags.sequence, flags.out,
                              ImportOptionsOf(flags));
  for (const vl::ImportedSequence& s : result.sequences) {
    std::printf("%s: %d frames, %d with ground truth\n", s.name.c_str(),
                s.frames, s.frames_with_ground_truth);
  }
  for (const std::string& note : result.notes)
    std::printf("note: %s\n", note.c_str());
  std::printf("wrote %s\n", result.manifest.string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-data", [&] { return Main(argc, argv); });
}
