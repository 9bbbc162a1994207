// vl-data import kitti|strecha|tum ROOT [SEQUENCE] --out DIR: converts a real
// dataset with ground truth into vl's layout (dataset.yaml, camera.yaml,
// image-folder sequences, TUM ground truth).
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "evaluation/importers/importers.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/tool_main.h"

namespace {

struct Flags {
  std::string kind, root, sequence, out;
  std::string survey_range, query_range;  // "A:B"; both or neither.
  std::string camera;
  std::string log_level = "warn";
  vl::ImportOptions options;  // The options set by flags directly.
};

void AddFlags(CLI::App* app, Flags* f) {
  CLI::App* import =
      app->add_subcommand("import",
                          "Imports a real dataset: kitti ROOT [SEQUENCE] "
                          "(KITTI odometry, default sequence 07), "
                          "strecha ROOT [SET] (a Strecha multi-view set, "
                          "ROOT/SET or ROOT itself), tum ROOT "
                          "[SEQUENCE] (a TUM RGB-D sequence folder, "
                          "ROOT/SEQUENCE or ROOT itself).");
  import->add_option("kind", f->kind, "kitti, strecha or tum")
      ->required()
      ->check(CLI::IsMember({"kitti", "strecha", "tum"}));
  import->add_option("root", f->root, "Dataset root folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  import->add_option("sequence", f->sequence, "Sequence or set inside ROOT");
  import->add_option("--out", f->out, "Output folder")->required();
  import->add_option(
      "--survey", f->survey_range,
      "Survey frames A:B (frames A to B-1); with --query. Default: even frames "
      "(kitti, tum)");
  import->add_option(
      "--query", f->query_range,
      "Query frames C:D; with --survey. Default: odd frames (kitti, tum)");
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
                   "tum: camera.yaml to use instead of known intrinsics")
      ->check(CLI::ExistingFile);
  import->add_flag("--copy", f->options.copy,
                   "Copy images instead of symlinking them");
  import->add_flag("--force", f->options.force,
                   "Replace the image folders of an earlier import");
  app->add_option("--log-level", f->log_level, "warn, info or debug");
}

// The import options the flags give.
vl::ImportOptions ImportOptionsOf(const Flags& f) {
  if (f.survey_range.empty() != f.query_range.empty()) {
    throw vl::UsageError("give --survey and --query together");
  }
  vl::ImportOptions options = f.options;
  if (!f.survey_range.empty()) {
    options.survey = vl::ParseFrameRange(f.survey_range);
    options.query = vl::ParseFrameRange(f.query_range);
  }
  options.camera = f.camera;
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
      vl::ImportDataset(flags.kind, flags.root, flags.sequence, flags.out,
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
