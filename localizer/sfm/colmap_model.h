#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "localizer/base/thread_pool.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/sfm/reconstruction.h"

namespace vl {

// Reads a COLMAP binary model (cameras.bin, images.bin, points3D.bin) from
// `dir`. Frame indices come from image names (ImageNameForFrame); track
// elements keep COLMAP's point2D index, which is the keypoint index of the
// database written by WriteColmapDatabase. Principal points are shifted back
// by -0.5 px to vl's pixel-centre convention. Supports one camera of model
// SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, OPENCV_FISHEYE or
// FULL_OPENCV (all eight coefficients kept). Throws FileError.
Reconstruction ReadColmapBinaryModel(const std::filesystem::path& dir);

// The one camera of a binary model's cameras.bin in `dir`, as
// ReadColmapBinaryModel reads it (any image names). Throws FileError.
Camera ReadColmapCamera(const std::filesystem::path& dir);

// The images of a COLMAP text model (images.txt, as model_converter writes
// it): image name -> world_from_cam in the model's frame. Image names are
// kept as COLMAP stores them (relative to its image path). Read through
// ReadColmapImages (localizer/geometry/trajectory_io.h), the one images.txt
// parser; throws FileError naming the file and line for a malformed file.
std::map<std::string, Rigid3d> ReadColmapImagesTxt(
    const std::filesystem::path& images_txt);

struct MapperOptions {
  std::string colmap = "colmap";  // Executable (PATH lookup).
  int num_threads = 0;            // --Mapper.num_threads; <= 0: the pool's.
  int min_num_matches = 15;       // Verified inliers for a pair to count.
  int min_model_size = 10;        // Registered images for a sub-model (count).
  // Initial pair: largest normalised |t_z| of its baseline (COLMAP's 0.95
  // turns away pairs whose baseline is within 18 deg of the optical axis; a
  // survey looks ahead, so 1.0 leaves the choice to the parallax test).
  double init_max_forward_motion = 0.95;  // Normalised |t_z|, (0, 1].
  double init_min_tri_angle = 16;         // Degrees; lower for short baselines.
  int init_min_num_inliers = 100;         // Verified inliers (count).
  // Database image ids (1-based positions in the frame list) of a forced
  // initial pair; -1: COLMAP chooses.
  int init_image_id1 = -1;
  int init_image_id2 = -1;
  bool multiple_models = true;  // Keep going after a break (sub-models).
  int ba_global_max_num_iterations = 50;  // Global BA iterations (count).
  // Global BA whenever the model has grown by this factor in images or in
  // points since the last one (COLMAP's 1.1). With distant pairs held to
  // small budgets (WindowSchedule) the mapper costs little more at 1.1 than
  // at 1.4 and maps closer to the truth: default cafe 131 s and 1.5 mm
  // median against 110 s and 2.0 mm, street 1.9 against 2.2 mm
  // (localizer/tools/builder/README.md). A final global BA runs regardless.
  double ba_global_images_ratio = 1.1;  // Growth factor, > 1.
  double ba_global_points_ratio = 1.1;  // Growth factor, > 1.
  unsigned seed = 0;                    // Mapper randomness (--random_seed).
  // Self-calibration: the bundle adjustments refine the focal length and the
  // distortion of the database's camera (fixed otherwise); the model read
  // back holds the refined camera.
  bool refine_intrinsics = false;

  void Check() const;
};

// The `colmap mapper` command line RunColmapMapper runs (pure; for tests and
// logs). `threads` is --Mapper.num_threads.
std::vector<std::string> ColmapMapperArguments(
    const std::filesystem::path& database,
    const std::filesystem::path& image_path,
    const std::filesystem::path& output_path, const MapperOptions& options,
    int threads);

struct SubModelSummary {
  std::filesystem::path dir;  // output/N.
  int registered_frames = 0;
  int points = 0;
};

struct MapperResult {
  bool success = false;
  std::string failure_reason;           // With the last lines of the log.
  Reconstruction reconstruction;        // The largest sub-model.
  ReconstructionStats stats;            // Of `reconstruction`.
  std::vector<SubModelSummary> models;  // All sub-models, largest first.
  std::filesystem::path log_path;       // COLMAP's stdout + stderr.
  double seconds = 0.0;                 // Wall clock of the mapper.
};

// Runs `colmap mapper` on the database with the intrinsics fixed (no focal,
// principal point or distortion refinement; focal and distortion refined
// with options.refine_intrinsics) in `work_dir` (created; holds
// sparse/N and mapper.log), and reads back the largest sub-model. A failed
// run or an empty result is a status with the reason, not an exception;
// FileError only when work_dir cannot be written.
MapperResult RunColmapMapper(const std::filesystem::path& database,
                             const std::filesystem::path& work_dir,
                             const MapperOptions& options,
                             const ThreadPool* pool);

}  // namespace vl
