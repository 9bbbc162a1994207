#include "localizer/sfm/colmap_commands.h"

#include <deque>
#include <fstream>

#include <spdlog/spdlog.h>

#include "localizer/base/process.h"

namespace vl {
namespace {

void Add(std::vector<std::string>* args, const std::string& flag,
         const std::string& value) {
  args->push_back(flag);
  args->push_back(value);
}

void Add(std::vector<std::string>* args, const std::string& flag,
         const std::filesystem::path& value) {
  Add(args, flag, value.string());
}

template <typename T>
void Add(std::vector<std::string>* args, const std::string& flag,
         const std::optional<T>& value) {
  if (!value) return;
  if constexpr (std::is_same_v<T, bool>) {
    Add(args, flag, std::string(*value ? "1" : "0"));
  } else {
    Add(args, flag, std::to_string(*value));
  }
}

// The bundle adjustments' intrinsics: fixed, or the focal length and the
// distortion refined (the principal point stays fixed either way).
void AddIntrinsics(std::vector<std::string>* args, bool refine) {
  const std::string flag = refine ? "1" : "0";
  Add(args, "--Mapper.ba_refine_focal_length", flag);
  Add(args, "--Mapper.ba_refine_principal_point", std::string("0"));
  Add(args, "--Mapper.ba_refine_extra_params", flag);
}

// The last `count` non-empty lines of a log, joined by " | ".
std::string LastLines(const std::filesystem::path& path, int count) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    lines.push_back(line);
    if (static_cast<int>(lines.size()) > count) lines.pop_front();
  }
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : " | ") + l;
  return out;
}

}  // namespace

std::vector<std::string> ColmapFeatureExtractorArgs(
    const ColmapFeatureExtractorOptions& o) {
  std::vector<std::string> args = {"feature_extractor"};
  Add(&args, "--database_path", o.database_path);
  Add(&args, "--image_path", o.image_path);
  if (!o.image_list_path.empty()) {
    Add(&args, "--image_list_path", o.image_list_path);
  }
  Add(&args, "--ImageReader.single_camera", std::string("1"));
  Add(&args, "--ImageReader.camera_model", o.camera.model_name);
  Add(&args, "--ImageReader.camera_params", o.camera.ParamsString());
  Add(&args, "--SiftExtraction.use_gpu", std::string("0"));
  Add(&args, "--SiftExtraction.num_threads", std::to_string(o.num_threads));
  Add(&args, "--SiftExtraction.max_num_features", o.max_num_features);
  return args;
}

std::vector<std::string> ColmapSequentialMatcherArgs(
    const ColmapSequentialMatcherOptions& o) {
  std::vector<std::string> args = {"sequential_matcher"};
  Add(&args, "--database_path", o.database_path);
  Add(&args, "--SiftMatching.use_gpu", std::string("0"));
  Add(&args, "--SiftMatching.num_threads", std::to_string(o.num_threads));
  Add(&args, "--SequentialMatching.overlap", o.overlap);
  Add(&args, "--SequentialMatching.quadratic_overlap", o.quadratic_overlap);
  return args;
}

std::vector<std::string> ColmapExhaustiveMatcherArgs(
    const ColmapExhaustiveMatcherOptions& o) {
  std::vector<std::string> args = {"exhaustive_matcher"};
  Add(&args, "--database_path", o.database_path);
  Add(&args, "--SiftMatching.use_gpu", std::string("0"));
  Add(&args, "--SiftMatching.num_threads", std::to_string(o.num_threads));
  return args;
}

std::vector<std::string> ColmapMatchesImporterArgs(
    const ColmapMatchesImporterOptions& o) {
  std::vector<std::string> args = {"matches_importer"};
  Add(&args, "--database_path", o.database_path);
  Add(&args, "--match_list_path", o.match_list_path);
  Add(&args, "--match_type", std::string("pairs"));
  Add(&args, "--SiftMatching.use_gpu", std::string("0"));
  Add(&args, "--SiftMatching.num_threads", std::to_string(o.num_threads));
  return args;
}

std::vector<std::string> ColmapMapperArgs(const ColmapMapperCommand& c) {
  std::vector<std::string> args = {"mapper"};
  Add(&args, "--database_path", c.database_path);
  Add(&args, "--image_path", c.image_path);
  Add(&args, "--output_path", c.output_path);
  Add(&args, "--random_seed", c.random_seed);
  AddIntrinsics(&args, c.refine_intrinsics);
  Add(&args, "--Mapper.extract_colors", c.extract_colors);
  Add(&args, "--Mapper.num_threads", std::to_string(c.num_threads));
  Add(&args, "--Mapper.min_num_matches", c.min_num_matches);
  Add(&args, "--Mapper.min_model_size", c.min_model_size);
  Add(&args, "--Mapper.multiple_models", c.multiple_models);
  Add(&args, "--Mapper.init_max_forward_motion", c.init_max_forward_motion);
  Add(&args, "--Mapper.init_min_tri_angle", c.init_min_tri_angle);
  Add(&args, "--Mapper.init_min_num_inliers", c.init_min_num_inliers);
  Add(&args, "--Mapper.ba_global_max_num_iterations",
      c.ba_global_max_num_iterations);
  Add(&args, "--Mapper.ba_global_images_ratio", c.ba_global_images_ratio);
  Add(&args, "--Mapper.ba_global_points_ratio", c.ba_global_points_ratio);
  Add(&args, "--Mapper.init_image_id1", c.init_image_id1);
  Add(&args, "--Mapper.init_image_id2", c.init_image_id2);
  return args;
}

std::vector<std::string> ColmapImageRegistratorArgs(
    const ColmapImageRegistratorOptions& o) {
  std::vector<std::string> args = {"image_registrator"};
  Add(&args, "--database_path", o.database_path);
  Add(&args, "--input_path", o.input_path);
  Add(&args, "--output_path", o.output_path);
  Add(&args, "--Mapper.num_threads", std::to_string(o.num_threads));
  AddIntrinsics(&args, false);
  return args;
}

std::vector<std::string> ColmapModelToTextArgs(
    const std::filesystem::path& input_path,
    const std::filesystem::path& output_path) {
  std::vector<std::string> args = {"model_converter"};
  Add(&args, "--input_path", input_path);
  Add(&args, "--output_path", output_path);
  Add(&args, "--output_type", std::string("TXT"));
  return args;
}

ColmapRunResult RunColmap(const std::string& colmap,
                          const std::vector<std::string>& args,
                          const std::filesystem::path& log, bool append_log) {
  ProcessOptions po;
  po.argv = {colmap};
  po.argv.insert(po.argv.end(), args.begin(), args.end());
  // COLMAP links Qt; without a display it must not look for one.
  po.environment = {"QT_QPA_PLATFORM=offscreen"};
  po.log_file = log;
  po.append_log = append_log;
  const std::string subcommand = args.empty() ? "" : args.front();
  spdlog::debug("colmap {} (log {})", subcommand, log.string());
  const ProcessResult r = RunProcess(po);
  ColmapRunResult result;
  result.seconds = r.wall_s;
  result.ok = r.ok();
  result.log_tail = LastLines(log, 5);
  if (!r.started) {
    result.error =
        "cannot start " + colmap + " " + subcommand + ": " + r.start_error;
  } else if (!r.ok()) {
    result.error = "colmap " + subcommand + " failed (" + r.Describe() +
                   "), see " + log.string() +
                   "; last log lines: " + result.log_tail;
  }
  return result;
}

}  // namespace vl
