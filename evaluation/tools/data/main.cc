// vl-data import kitti|strecha|tum ROOT [SEQUENCE] --out DIR: converts a real
// dataset with ground truth into vl's layout (dataset.yaml, camera.yaml,
// image-folder sequences, TUM ground truth).
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "evaluation/importers/importers.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/tool_main.h"

namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Dataset utilities."};
  app.require_subcommand(1);
  CLI::App* import =
      app.add_subcommand("import",
                         "Imports a real dataset: kitti ROOT [SEQUENCE] (KITTI "
                         "odometry, default sequence 07), "
                         "strecha ROOT [SET] (a Strecha multi-view set, "
                         "ROOT/SET or ROOT itself), tum ROOT "
                         "[SEQUENCE] (a TUM RGB-D sequence folder, "
                         "ROOT/SEQUENCE or ROOT itself).");
  std::string kind, root, sequence, out, survey_range, query_range, camera;
  std::string log_level = "warn";
  vl::ImportOptions options;
  import->add_option("kind", kind, "kitti, strecha or tum")
      ->required()
      ->check(CLI::IsMember({"kitti", "strecha", "tum"}));
  import->add_option("root", root, "Dataset root folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  import->add_option("sequence", sequence, "Sequence or set inside ROOT");
  import->add_option("--out", out, "Output folder")->required();
  import->add_option(
      "--survey", survey_range,
      "Survey frames A:B (frames A to B-1); with --query. Default: even frames "
      "(kitti, tum)");
  import->add_option(
      "--query", query_range,
      "Query frames C:D; with --survey. Default: odd frames (kitti, tum)");
  import
      ->add_option("--max-size", options.max_size,
                   "strecha: downscale so the longest side is at most N pixels "
                   "(0: keep)")
      ->check(CLI::NonNegativeNumber);
  import
      ->add_option("--tolerance", options.association_tolerance_s,
                   "tum: largest image/ground-truth time gap, seconds")
      ->check(CLI::PositiveNumber);
  import
      ->add_option("--camera", camera,
                   "tum: camera.yaml to use instead of known intrinsics")
      ->check(CLI::ExistingFile);
  import->add_flag("--copy", options.copy,
                   "Copy images instead of symlinking them");
  import->add_flag("--force", options.force,
                   "Replace the image folders of an earlier import");
  app.add_option("--log-level", log_level, "warn, info or debug");
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  vl::SetLogLevel(log_level);
  if (survey_range.empty() != query_range.empty()) {
    throw vl::UsageError("give --survey and --query together");
  }
  if (!survey_range.empty()) {
    if (kind == "strecha")
      throw vl::UsageError("strecha imports every image as the survey");
    options.survey = vl::ParseFrameRange(survey_range);
    options.query = vl::ParseFrameRange(query_range);
  }
  options.camera = camera;
  options.progress = vl::ConsoleProgress();

  vl::ImportResult result;
  if (kind == "kitti") {
    result =
        vl::ImportKitti(root, sequence.empty() ? "07" : sequence, out, options);
  } else {
    const std::filesystem::path folder =
        sequence.empty() ? std::filesystem::path(root)
                         : std::filesystem::path(root) / sequence;
    if (!std::filesystem::is_directory(folder)) {
      throw vl::UsageError(folder.string() + " is not a folder");
    }
    result = kind == "strecha" ? vl::ImportStrecha(folder, out, options)
                               : vl::ImportTumRgbd(folder, out, options);
  }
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
