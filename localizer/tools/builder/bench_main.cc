// vl-build-bench: vl-build's measured targets on one dataset, in one run:
// registered ratio and camera-centre error after survey-gt, compression ratio
// all/all vs >=N/mean, and vl's build time against COLMAP's own pipeline
// (feature_extractor + sequential_matcher + mapper as subprocesses) on the
// same selected frames, with registered frames and error for both.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/base/stats.h"
#include "localizer/base/thread_pool.h"
#include "localizer/base/tool_main.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/tum.h"
#include "localizer/mapping/build_pipeline.h"
#include "localizer/sfm/colmap_commands.h"
#include "localizer/sfm/colmap_database.h"
#include "localizer/sfm/colmap_model.h"
#include "localizer/tools/builder/build_flags.h"

namespace {

// Runs one COLMAP stage, its output appended to `log`, saying on stderr when
// it starts and ends, since each can take many minutes with no other output.
double Run(const std::string& colmap, const std::vector<std::string>& args,
           const std::filesystem::path& log) {
  std::cerr << "colmap " << args.front() << " ... (log " << log.string()
            << ")\n";
  const vl::ColmapRunResult r = vl::RunColmap(colmap, args, log, true);
  if (!r.ok) throw vl::Error(r.error);
  std::cerr << "colmap " << args.front() << " done in " << r.seconds << " s\n";
  return r.seconds;
}

struct ColmapRun {
  double extract_s = 0, match_s = 0, mapper_s = 0;
  int registered = 0;
  int points = 0;
  int sub_models = 0;
  vl::AlignmentResult alignment;
};

ColmapRun RunColmapPipeline(const vl::BuildResult& built,
                            const vl::Camera& camera, const vl::Trajectory& gt,
                            const std::filesystem::path& dir,
                            const std::string& colmap, int threads,
                            int max_features) {
  const std::filesystem::path images = dir / "images", sparse = dir / "sparse";
  const std::filesystem::path db = dir / "database.db",
                              log = dir / "colmap.log";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(images);
  std::filesystem::create_directories(sparse);
  for (const auto& [frame, image] : built.images) {
    cv::imwrite((images / vl::ImageNameForFrame(frame)).string(),
                vl::AsMat(image));
  }
  // Intrinsics fixed, as vl-build does.
  vl::ColmapFeatureExtractorOptions extract;
  extract.database_path = db;
  extract.image_path = images;
  extract.camera = vl::ToColmapCamera(camera);
  extract.num_threads = threads;
  extract.max_num_features = max_features;
  vl::ColmapSequentialMatcherOptions match;
  match.database_path = db;
  match.num_threads = threads;
  vl::ColmapMapperCommand mapper;
  mapper.database_path = db;
  mapper.image_path = images;
  mapper.output_path = sparse;
  mapper.num_threads = threads;
  ColmapRun run;
  run.extract_s = Run(colmap, vl::ColmapFeatureExtractorArgs(extract), log);
  run.match_s = Run(colmap, vl::ColmapSequentialMatcherArgs(match), log);
  run.mapper_s = Run(colmap, vl::ColmapMapperArgs(mapper), log);
  vl::Reconstruction best;
  for (const auto& entry : std::filesystem::directory_iterator(sparse)) {
    if (!entry.is_directory()) continue;
    ++run.sub_models;
    vl::Reconstruction r = vl::ReadColmapBinaryModel(entry.path());
    if (r.images.size() > best.images.size()) best = std::move(r);
  }
  run.registered = static_cast<int>(best.images.size());
  run.points = static_cast<int>(best.points.size());
  run.alignment = vl::AlignCentres(vl::CameraCentres(best, built.frame_times),
                                   gt, vl::Sim3Options{}, 0.2, "survey-gt");
  return run;
}

// The command line, each flag bound to the option it sets.
struct Command {
  vl::BuildOptions options = vl::BuildOptions::ForColmapComparison();
  std::string work, colmap = "colmap", json_out;
  vl::BuildFlagValues given;  // For ApplyBuildFlags.
  int threads = 0;
  bool skip_colmap = false;
};

void AddFlags(CLI::App* app, Command* c) {
  app->add_option("--dataset", c->options.dataset,
                  "dataset.yaml (with survey ground truth)")
      ->required();
  vl::AddBuildFlags(app, &c->options, &c->given);
  app->add_option("--min-frames", c->options.compression.min_frames,
                  "N of the >=N/mean compression row")
      ->capture_default_str();
  app->add_option("--threads", c->threads, "Worker threads (0 = all cores)");
  app->add_option("--work-dir", c->work, "Scratch folder (kept)");
  app->add_option("--colmap", c->colmap, "COLMAP executable")
      ->capture_default_str();
  app->add_option("--json", c->json_out, "Also write the figures as JSON");
  app->add_flag("--skip-colmap", c->skip_colmap, "Only measure vl-build");
}

// The scratch folder, with the build options completed for it.
std::filesystem::path ApplyFlags(Command* c) {
  vl::SetLogLevel("warn");
  vl::ApplyBuildFlags(c->given, &c->options);
  const std::filesystem::path scratch =
      c->work.empty()
          ? std::filesystem::temp_directory_path() / "vl-build-bench"
          : std::filesystem::path(c->work);
  vl::EnsureWritableDirectory(scratch);
  c->options.work_dir = scratch / "vl";
  c->options.keep_work_dir = true;
  c->options.keep_images = true;
  c->options.mapper.colmap = c->colmap;
  return scratch;
}

// vl's figures into `j`, printed; returns vl's build seconds. Every stage
// from decoding the video to the compressed model counts against vl,
// although COLMAP's half is handed the selected frames as image files and
// does no alignment or compression.
double ReportVl(const vl::BuildResult& built, const vl::BuildOptions& options,
                nlohmann::json* j) {
  double vl_s = 0.0;
  std::string vl_stages;
  nlohmann::json vl_stages_json;
  for (const auto& [stage, s] : built.stages_s) {
    vl_s += s;
    vl_stages += (vl_stages.empty() ? "" : " + ") + stage + " " +
                 std::to_string(static_cast<int>(s + 0.5)) + " s";
    vl_stages_json[stage] = s;
  }
  const vl::SummaryStats vl_err = vl::Summarize(built.alignment.residuals_m);
  const vl::StorageTable& table = built.compression.table;
  const double selected = static_cast<double>(built.selected_frames.size());
  (*j)["dataset"] = options.dataset.string();
  (*j)["selected_frames"] = built.selected_frames.size();
  (*j)["vl"] = {
      {"registered_frames", built.registered_frames},
      {"registered_ratio", built.registered_frames / selected},
      {"points", built.reconstruction_stats.points},
      {"centre_error_m",
       {{"median", vl_err.median}, {"p90", vl_err.p90}, {"max", vl_err.max}}},
      {"time_s", vl_s},
      {"stages_s", vl_stages_json},
      {"mapper_runs", built.mapper_attempts.size()},
      {"pairs_disagreeing",
       built.KeptMapperAttempt()->consistency.disagreeing_pairs},
      {"pairs_compared", built.KeptMapperAttempt()->consistency.pairs}};
  (*j)["compression"] = {{"all_all_bytes", table.all_all.bytes},
                         {"min_mean_bytes", table.min_mean.bytes},
                         {"min_frames", table.min_frames},
                         {"ratio", table.CompressionRatio()}};
  std::cout << "dataset: " << options.dataset.string() << " (every "
            << options.selection.frame_step << " frames, " << selected
            << " selected)\n"
            << "vl:     registered " << built.registered_frames << "/"
            << selected << " (" << 100.0 * built.registered_frames / selected
            << "%), centre error median " << vl_err.median << " m (p90 "
            << vl_err.p90 << ", max " << vl_err.max << ") after survey-gt, "
            << vl_stages << " = " << vl_s << " s\n"
            << "storage: " << table.all_all.name << " " << table.all_all.points
            << " pts " << table.all_all.descriptors << " desc "
            << table.all_all.bytes << " B; " << table.min_all.name << " "
            << table.min_all.points << " pts " << table.min_all.descriptors
            << " desc " << table.min_all.bytes << " B; " << table.min_mean.name
            << " " << table.min_mean.points << " pts " << table.min_mean.bytes
            << " B; ratio " << table.CompressionRatio() << "x (target >= 12x)\n"
            << vl::MapperAttemptsSummary(built);
  return vl_s;
}

// COLMAP's own pipeline on the same frames: its figures into `j`, printed.
void ReportColmap(const vl::BuildResult& built, const Command& c,
                  const std::filesystem::path& scratch, int threads,
                  double vl_s, nlohmann::json* j) {
  const vl::DatasetManifest manifest =
      vl::ReadDatasetManifest(c.options.dataset);
  const vl::Camera camera = vl::ReadCameraYaml(manifest.camera);
  const vl::Trajectory gt = vl::ReadTum(manifest.survey.ground_truth);
  const ColmapRun run =
      RunColmapPipeline(built, camera, gt, scratch / "colmap", c.colmap,
                        threads, c.options.sift.max_features);
  const double colmap_s = run.extract_s + run.match_s + run.mapper_s;
  const vl::SummaryStats err = vl::Summarize(run.alignment.residuals_m);
  (*j)["colmap"] = {
      {"registered_frames", run.registered},
      {"points", run.points},
      {"sub_models", run.sub_models},
      {"centre_error_m", {{"median", err.median}, {"p90", err.p90}}},
      {"alignment_ok", run.alignment.ok},
      {"time_s", colmap_s},
      {"extract_s", run.extract_s},
      {"match_s", run.match_s},
      {"mapper_s", run.mapper_s}};
  (*j)["time_ratio_vl_over_colmap"] = vl_s / colmap_s;
  std::cout << "colmap: registered " << run.registered << "/"
            << built.selected_frames.size() << " (largest of " << run.sub_models
            << " models)"
            << ", centre error median " << err.median << " m (p90 " << err.p90
            << ")" << (run.alignment.ok ? "" : " [alignment failed]")
            << ", extract " << run.extract_s << " s + match " << run.match_s
            << " s + mapper " << run.mapper_s << " s = " << colmap_s << " s\n"
            << "build time ratio vl/colmap: " << vl_s / colmap_s
            << " (target <= 0.5)\n";
}

int Bench(Command* c) {
  const std::filesystem::path scratch = ApplyFlags(c);
  vl::ThreadPool pool(vl::ResolveThreadCount(c->threads));
  c->options.mapper.num_threads = pool.num_threads();
  const vl::BuildResult built =
      vl::BuildModel(c->options, &pool, vl::ConsoleProgress());
  nlohmann::json j;
  const double vl_s = ReportVl(built, c->options, &j);
  if (!c->skip_colmap) {
    ReportColmap(built, *c, scratch, pool.num_threads(), vl_s, &j);
  }
  if (!c->json_out.empty()) vl::WriteFileAtomic(c->json_out, j.dump(2) + "\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-build-bench", [&]() -> int {
    CLI::App app{
        "Measures vl-build against its targets and COLMAP's own "
        "pipeline."};
    Command command;
    AddFlags(&app, &command);
    if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
      return *exit_code;
    }
    return Bench(&command);
  });
}
