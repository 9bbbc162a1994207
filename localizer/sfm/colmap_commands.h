#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "localizer/sfm/colmap_database.h"

namespace vl {

// COLMAP's command lines, built in one place from typed options: one function
// per subcommand vl runs (vl-build's mapper, the peer baseline, vl-build-bench
// and vl-synth-check). Each returns the arguments after the executable,
// subcommand first. An option left unset (nullopt) is not passed, so COLMAP's
// own default applies. Features are always extracted and matched on the CPU.

struct ColmapFeatureExtractorOptions {
  std::filesystem::path database_path;
  std::filesystem::path image_path;
  std::filesystem::path image_list_path;  // Only these images; empty = all.
  ColmapCamera camera;   // One camera for every image, its intrinsics known.
  int num_threads = -1;  // Threads (count); -1 = all cores.
  std::optional<int> max_num_features;  // SIFT keypoints per image (count).
};
std::vector<std::string> ColmapFeatureExtractorArgs(
    const ColmapFeatureExtractorOptions& options);

struct ColmapSequentialMatcherOptions {
  std::filesystem::path database_path;
  int num_threads = -1;                   // Threads (count); -1 = all cores.
  std::optional<int> overlap;             // Neighbours matched (count).
  std::optional<bool> quadratic_overlap;  // Also neighbours 2^k apart.
};
std::vector<std::string> ColmapSequentialMatcherArgs(
    const ColmapSequentialMatcherOptions& options);

struct ColmapExhaustiveMatcherOptions {
  std::filesystem::path database_path;
  int num_threads = -1;  // Threads (count); -1 = all cores.
};
std::vector<std::string> ColmapExhaustiveMatcherArgs(
    const ColmapExhaustiveMatcherOptions& options);

// matches_importer --match_type pairs: matches (and verifies) the image pairs
// listed in match_list_path, one "NAME1 NAME2" per line.
struct ColmapMatchesImporterOptions {
  std::filesystem::path database_path;
  std::filesystem::path match_list_path;
  int num_threads = -1;  // Threads (count); -1 = all cores.
};
std::vector<std::string> ColmapMatchesImporterArgs(
    const ColmapMatchesImporterOptions& options);

// mapper. The intrinsics stay fixed (no focal, principal point or
// distortion refinement) unless refine_intrinsics, which refines the focal
// length and the distortion (self-calibration; the principal point stays).
struct ColmapMapperCommand {
  std::filesystem::path database_path;
  std::filesystem::path image_path;
  std::filesystem::path output_path;
  bool refine_intrinsics = false;
  std::optional<unsigned> random_seed;
  std::optional<bool> extract_colors;  // Reads the images when true.
  int num_threads = -1;                // Threads (count); -1 = all cores.
  std::optional<int> min_num_matches;  // Verified inliers per pair (count).
  std::optional<int> min_model_size;   // Images per sub-model (count).
  std::optional<bool> multiple_models;
  std::optional<double> init_max_forward_motion;    // Normalised |t_z|.
  std::optional<double> init_min_tri_angle;         // Degrees.
  std::optional<int> init_min_num_inliers;          // Count.
  std::optional<int> ba_global_max_num_iterations;  // Count.
  std::optional<double> ba_global_images_ratio;     // Growth factor.
  std::optional<double> ba_global_points_ratio;     // Growth factor.
  // Database image ids of a forced initial pair (both or neither).
  std::optional<int> init_image_id1;
  std::optional<int> init_image_id2;
};
std::vector<std::string> ColmapMapperArgs(const ColmapMapperCommand& command);

// image_registrator: registers the database's new images into the model at
// input_path (intrinsics fixed, as for the mapper).
struct ColmapImageRegistratorOptions {
  std::filesystem::path database_path;
  std::filesystem::path input_path;
  std::filesystem::path output_path;
  int num_threads = -1;  // Threads (count); -1 = all cores.
};
std::vector<std::string> ColmapImageRegistratorArgs(
    const ColmapImageRegistratorOptions& options);

// model_converter to the text format (cameras.txt, images.txt,
// points3D.txt).
std::vector<std::string> ColmapModelToTextArgs(
    const std::filesystem::path& input_path,
    const std::filesystem::path& output_path);

struct ColmapRunResult {
  bool ok = false;
  // Why it failed, naming the subcommand, the exit status or start error and
  // the log; empty when ok.
  std::string error;
  std::string log_tail;  // The log's last lines, joined by " | ".
  double seconds = 0.0;  // Wall clock.
};

// Runs `colmap` (a path, or a name looked up on PATH) with `args` (as built
// above), stdout and stderr written to `log` (appended with append_log).
// Failures are a status, not an exception.
ColmapRunResult RunColmap(const std::string& colmap,
                          const std::vector<std::string>& args,
                          const std::filesystem::path& log,
                          bool append_log = false);

}  // namespace vl
