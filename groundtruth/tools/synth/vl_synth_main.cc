// vl-synth: records a synthetic world into a dataset folder (docs/dataset.md).

#include <cstdio>
#include <regex>
#include <string>

#include <CLI/CLI.hpp>

#include "groundtruth/synth/dataset.h"
#include "groundtruth/synth/world.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/thread_pool.h"
#include "localizer/base/tool_main.h"

namespace {

void ParseSize(const std::string& text, int* width, int* height) {
  static const std::regex kSize(R"((\d{1,5})x(\d{1,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, kSize)) {
    throw vl::UsageError("--size must be WxH, e.g. 1280x720 (got '" + text +
                         "')");
  }
  *width = std::stoi(m[1]);
  *height = std::stoi(m[2]);
  if (*width < 16 || *height < 16 || *width % 2 || *height % 2) {
    throw vl::UsageError("--size must be even and at least 16x16 (got '" +
                         text + "')");
  }
}

int Main(int argc, char** argv) {
  CLI::App app{
      "Generates a synthetic street or cafe dataset: survey and query "
      "videos with ground truth, GPS, control points, landmarks and "
      "chalk-mark photos."};
  std::string world = "street";
  std::string out;
  uint64_t seed = 1;
  bool quick = false;
  double length_m = 0.0;
  std::string size;
  double fps = 0.0;
  bool vehicle = false;
  bool aliased = false;
  bool force = false;
  bool survey_only = false;
  bool phone = false;
  int threads = 0;
  std::string log_level = "info";
  app.add_option("--world", world, "street or cafe")->required();
  app.add_option("--out", out, "Output folder")->required();
  app.add_option("--seed", seed, "Random seed (same seed, same dataset)");
  app.add_flag("--quick", quick, "Small preset: 640x360, 15 m, 10 fps");
  app.add_option("--length-m", length_m, "World length, metres (default 60)");
  app.add_option("--size", size, "Frame size WxH (default 1280x720)");
  app.add_option("--fps", fps, "Frame rate (default 30)");
  app.add_flag("--vehicle", vehicle,
               "Drive at about 10 m/s instead of walking");
  app.add_flag("--aliased", aliased,
               "Street only: one building front per side repeated every 10 m, "
               "so that distant frames match wrongly");
  app.add_flag("--force", force, "Overwrite an existing dataset in --out");
  app.add_flag("--survey-only", survey_only,
               "Only the survey video, its ground truth and GPS (no queries)");
  app.add_flag("--phone", phone,
               "A hand-held phone's recording: portrait, variable frame "
               "rate, lens distortion, rolling shutter, auto-exposure, GPS "
               "on its own clock, a calibration video; camera.yaml only "
               "nominal (the truth in camera_true.yaml)");
  app.add_option("--threads", threads, "Worker threads (0 = all cores)");
  app.add_option("--log-level", log_level, "info, warn or debug");
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }

  vl::SetLogLevel(log_level);
  vl::synth::DatasetOptions options;
  options.world = vl::synth::ParseWorldType(world);
  options.seed = seed;
  options.vehicle = vehicle;
  options.aliased = aliased;
  options.force = force;
  options.survey_only = survey_only;
  options.phone = phone;
  if (quick) vl::synth::ApplyQuickPreset(&options);
  if (length_m != 0.0) options.length_m = length_m;
  if (!size.empty()) ParseSize(size, &options.width, &options.height);
  if (fps != 0.0) options.fps = fps;
  try {
    options.Check();
  } catch (const vl::ConfigError& e) {
    throw vl::UsageError(e.what());
  }

  vl::ThreadPool pool(vl::ResolveThreadCount(threads));
  const vl::synth::DatasetResult result =
      vl::synth::GenerateDataset(options, out, &pool, vl::ConsoleProgress());
  std::printf("wrote %s: %ld video frames, %ld photos in %.1f s\n",
              result.manifest.c_str(), result.frames, result.photos,
              result.seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-synth", [&] { return Main(argc, argv); });
}
