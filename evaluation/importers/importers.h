#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "localizer/base/progress.h"

namespace vl {

// Importers of real datasets into vl's layout (docs/dataset.md):
// DIR/dataset.yaml, DIR/camera.yaml, image-folder sequences DIR/<name>/ with
// DIR/<name>_times.txt and TUM ground truth DIR/<name>_gt.txt (world_from_cam).
// Source images are symlinked (or copied), never modified. Inputs whose counts
// or timestamps do not line up are refused with a FileError naming the file.

// Frames [first, end) of a source sequence, 0-based.
struct FrameRange {
  int first = 0;
  int end = 0;
};

// Parses "A:B" (frames A to B-1); throws UsageError otherwise.
FrameRange ParseFrameRange(const std::string& text);

struct ImportOptions {
  // Survey and query frame ranges; both unset: even frames survey, odd query.
  std::optional<FrameRange> survey;
  std::optional<FrameRange> query;
  bool copy = false;   // Copy images instead of symlinking them.
  bool force = false;  // Replace the survey/query folders of an earlier import.
  int max_size =
      0;  // Strecha: longest image side after downscaling, pixels; 0 = as is.
  double association_tolerance_s =
      0.02;  // TUM RGB-D: image/ground-truth time gap, seconds.
  // TUM RGB-D: camera.yaml to use instead of the intrinsics known for the
  // sequence.
  std::filesystem::path camera;
  ProgressCallback progress;  // Optional.

  void Check() const;
};

struct ImportedSequence {
  std::string name;
  int frames = 0;
  int frames_with_ground_truth = 0;
};

struct ImportResult {
  std::filesystem::path manifest;           // DIR/dataset.yaml.
  std::vector<ImportedSequence> sequences;  // Survey first.
  std::vector<std::string>
      notes;  // Things the user should know (frames without GT).
};

// KITTI odometry: ROOT/sequences/SEQ/{image_0,calib.txt,times.txt},
// ROOT/poses/SEQ.txt.
ImportResult ImportKitti(const std::filesystem::path& root,
                         const std::string& sequence,
                         const std::filesystem::path& out,
                         const ImportOptions& options);

// Strecha multi-view set (ROOT = the set folder, e.g. .../fountain-P11):
// images/*.jpg, images/K.txt, gt_dense_cameras/<image>.camera. Every image is
// a survey frame (kind intermittent) with its ground truth; no queries.
ImportResult ImportStrecha(const std::filesystem::path& root,
                           const std::filesystem::path& out,
                           const ImportOptions& options);

// TUM RGB-D sequence (ROOT = the sequence folder): rgb.txt, groundtruth.txt,
// rgb/*.png. Times are written relative to the first image.
ImportResult ImportTumRgbd(const std::filesystem::path& root,
                           const std::filesystem::path& out,
                           const ImportOptions& options);

// The importer named `kind` ("kitti", "strecha" or "tum") on ROOT: kitti
// reads sequence `sequence` (default "07"); strecha and tum read the folder
// ROOT/SEQUENCE, or ROOT itself when `sequence` is empty. Throws UsageError
// for another kind, a folder that is not one, or frame ranges for strecha
// (every image is its survey).
ImportResult ImportDataset(const std::string& kind,
                           const std::filesystem::path& root,
                           const std::string& sequence,
                           const std::filesystem::path& out,
                           const ImportOptions& options);

}  // namespace vl
