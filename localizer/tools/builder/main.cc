// vl-build: a localization model from a survey video (docs/model.md).
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/thread_pool.h"
#include "localizer/base/tool_main.h"
#include "localizer/mapping/build_pipeline.h"
#include "localizer/model/model.h"
#include "localizer/model/ply.h"
#include "localizer/tools/builder/build_flags.h"

namespace {

// The command line, each flag bound to the option it sets.
struct Command {
  vl::BuildOptions options;
  std::string out, report, ply, descriptors = "all", log_level = "warn";
  vl::BuildFlagValues given;  // For ApplyBuildFlags.
  int threads = 0;
  uint64_t seed = 0;  // The matching's kd-trees and the mapper.
};

void AddFlags(CLI::App* app, Command* c) {
  vl::BuildOptions& o = c->options;
  app->add_option("--dataset", o.dataset, "dataset.yaml")->required();
  app->add_option("--out", c->out, "Model file to write (.vlm)")->required();
  app->add_option("--align", o.align,
                  "survey-gt | none | control:FILE | gps[:FILE] (without FILE: "
                  "the dataset's survey gps) | "
                  "distance:A,B,METRES (scale from the taped distance between "
                  "landmarks A and B, passed at the survey's clicks)")
      ->capture_default_str();
  app->add_option(
      "--orient", o.orient,
      "distance: none (the scaled model keeps the mapper's axes) | "
      "gps[:FILE] (rotation and position from the GPS track; without "
      "FILE the dataset's survey gps)");
  app->add_option("--gps-offset", o.gps_offset,
                  "gps: seconds the video started after the track's first fix, "
                  "or auto (estimated by the alignment); default: the video's "
                  "creation time, else the first fix");
  app->add_option("--camera-tilt-deg", o.alignment.camera_tilt_deg,
                  "gps: how far the cameras' mean up axis may be from "
                  "vertical (degrees); a GPS fit's vertical is weighed "
                  "against it; 0 keeps the track's vertical (cameras that "
                  "look down)")
      ->capture_default_str();
  app->add_option("--priors", o.priors,
                  "Positions for prior bundle adjustment: TUM (optional last "
                  "column: sigma, metres), GPX (.gpx) or survey-gt (the "
                  "dataset's survey ground truth, a TUM file)");
  app->add_flag("--refine-intrinsics", o.mapper.refine_intrinsics,
                "Self-calibration: COLMAP refines the focal length and the "
                "distortion on the survey (a PINHOLE camera gains OPENCV "
                "terms); the model keeps the refined camera");
  app->add_option("--min-frames", o.compression.min_frames,
                  "Drop points seen in fewer frames")
      ->capture_default_str();
  app->add_option("--descriptors", c->descriptors, "all | mean")
      ->capture_default_str();
  vl::AddBuildFlags(app, &o, &c->given);
  app->add_flag("--unordered", o.matching.unordered,
                "Match all frame pairs instead of the temporal window (image "
                "sets without video order; automatic for a survey of stills)");
  app->add_option("--seed", c->seed,
                  "Seeds the matching's kd-trees and COLMAP's mapper "
                  "(--random_seed; same seed, same matches; the threaded "
                  "mapper may still differ between runs)")
      ->capture_default_str();
  app->add_option("--threads", c->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  app->add_option("--report", c->report, "Build report (JSON)");
  app->add_flag("--force", o.force,
                "Write the model even if it fails its checks (the failure "
                "stays in the report)");
  app->add_option("--locations", o.locations,
                  "Named locations CSV: id,name,x,y,z");
  app->add_option("--ply", c->ply, "Point cloud export (PLY, world frame)");
  app->add_option("--work-dir", o.work_dir, "Scratch folder for COLMAP (kept)");
  app->add_option("--colmap", o.mapper.colmap, "COLMAP executable")
      ->capture_default_str();
  app->add_option("--log-level", c->log_level, "warn | info | debug")
      ->capture_default_str();
}

// The flags that need more than a binding, then the checks, before any work.
void ApplyFlags(Command* c) {
  vl::SetLogLevel(c->log_level);
  vl::ApplyBuildFlags(c->given, &c->options);
  c->options.matching.descriptor.seed = c->seed;
  c->options.mapper.seed = static_cast<unsigned>(c->seed);
  c->options.compression.descriptors = vl::ParseDescriptorMode(c->descriptors);
  if (!c->options.work_dir.empty()) c->options.keep_work_dir = true;
  c->options.Check();
  // Fail on an unwritable output before hours of work, not after.
  vl::EnsureWritableDirectory(std::filesystem::absolute(c->out).parent_path());
  if (!c->report.empty()) {
    vl::EnsureWritableDirectory(
        std::filesystem::absolute(c->report).parent_path());
  }
}

void PrintSummary(const vl::BuildResult& result, const std::string& out,
                  long bytes) {
  std::cout << "vl-build: " << out << ": " << result.registered_frames << "/"
            << result.selected_frames.size() << " frames registered, "
            << result.model.points.size() << " points, "
            << result.model.descriptors.rows() << " descriptors, " << bytes
            << " bytes; alignment " << result.alignment.method << " rms "
            << result.alignment.rms_m << " m; " << result.total_s << " s\n";
  std::cout << vl::MapperAttemptsSummary(result);
  if (result.model.camera.source == "self-calibration") {
    const vl::Camera& a = result.initial_camera;
    const vl::Camera& b = result.model.camera;
    std::cout << "vl-build: intrinsics refined: fx " << a.fx << " -> " << b.fx
              << ", fy " << a.fy << " -> " << b.fy << " px, k1 " << a.k1
              << " -> " << b.k1 << ", k2 " << a.k2 << " -> " << b.k2 << "\n";
  }
  if (!result.judgement.passed()) {
    std::cout << "vl-build: warning: written with --force, failing its "
                 "checks: "
              << result.judgement.Failures() << "\n";
  }
}

int Build(Command* c) {
  ApplyFlags(c);
  vl::ThreadPool pool(vl::ResolveThreadCount(c->threads));
  c->options.mapper.num_threads = pool.num_threads();
  const vl::BuildResult result =
      vl::BuildModel(c->options, &pool, vl::ConsoleProgress());
  // A model failing its checks is not written; its report is, saying why.
  const std::string refusal = vl::BuildRefusal(result, c->options);
  long bytes = 0;
  if (refusal.empty()) {
    vl::SaveModel(c->out, result.model);
    bytes = static_cast<long>(std::filesystem::file_size(c->out));
    if (!c->ply.empty()) vl::WritePly(c->ply, result.model, true);
  }
  if (!c->report.empty()) {
    vl::WriteFileAtomic(c->report,
                        vl::BuildReportJson(result, c->options, bytes));
  }
  if (!refusal.empty()) throw vl::Error(refusal);
  PrintSummary(result, c->out, bytes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-build", [&]() -> int {
    CLI::App app{
        "Builds a localization model (.vlm) from a dataset's survey video."};
    Command command;
    AddFlags(&app, &command);
    if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
      return *exit_code;
    }
    return Build(&command);
  });
}
