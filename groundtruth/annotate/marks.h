#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "groundtruth/annotate/path.h"
#include "localizer/base/image.h"
#include "localizer/base/thread_pool.h"

namespace vl::annotate {

// Chalk-mark survey: photos taken at marks spaced evenly along a path.
struct MarksOptions {
  double spacing_m = 1.524;  // Distance between consecutive marks (metres).
  int start_mark = 0;        // Mark number of the first photo.
  std::vector<int> skip;     // Marks known to have no photo (mark numbers).
  // A photo within this fraction of the median gap after the previous one...
  double duplicate_gap_ratio = 0.6;  // (unitless)
  // ...and this similar to it is a duplicate: the mean absolute difference of
  // thumbnails normalised to zero mean and unit deviation (unitless) is below
  // duplicate_difference, or below duplicate_relative times the median
  // difference between consecutive photos (hand-held retakes differ by a few
  // degrees; consecutive marks by a step forward).
  double duplicate_difference = 0.25;
  double duplicate_relative = 0.75;
  double skip_gap_ratio = 1.7;  // A gap this many median gaps long skips marks.
  int thumbnail_width = 32;     // Thumbnail for the similarity test (pixels).
  void Check() const;           // Throws ConfigError.
};

struct Photo {
  std::string name;  // File name.
  std::filesystem::path path;
  std::optional<double>
      time_s;       // EXIF DateTimeOriginal (+ sub-seconds), Unix seconds.
  Image thumbnail;  // Grey, thumbnail_width wide.
};

// EXIF DateTimeOriginal (with SubSecTimeOriginal) as seconds since the Unix
// epoch, read as UTC; nullopt when the file has no such tag.
std::optional<double> ReadExifTime(const std::filesystem::path& path);

// The JPEG/PNG photos in `dir`, ordered by EXIF time when every photo has one
// (*by_exif = true), by file name otherwise. Throws FileError naming a photo
// that cannot be decoded, or the folder if it has no photos.
std::vector<Photo> LoadPhotos(const std::filesystem::path& dir,
                              const MarksOptions& options, bool* by_exif,
                              ThreadPool* pool = nullptr);

struct MarkAssignment {
  std::string photo;
  int mark = 0;
  double distance_m = 0.0;   // Along the path.
  Eigen::Vector3d position;  // World metres.
  bool duplicate = false;    // Same mark as the previous photo.
  int skipped_before = 0;    // Marks without a photo just before this one.
};

struct MarksResult {
  std::vector<MarkAssignment> rows;  // One per photo, in order.
  std::vector<int> skipped_marks;  // Marks with no photo (detected or --skip).
  int duplicates = 0;
  int beyond_path = 0;  // Marks past the end of the path (extrapolated).
};

// Assigns ordered photos to consecutive marks: a duplicate takes the previous
// photo's mark, a long gap (or a --skip) moves on past the missing marks.
MarksResult AssignMarks(const std::vector<Photo>& photos, const Polyline& path,
                        const MarksOptions& options);

// MARKS.csv (docs/outputs.md): `photo,mark,distance_m,x,y,z`, atomically.
void WriteMarksCsv(const std::filesystem::path& path,
                   const MarksResult& result);
// Reads MARKS.csv back; throws FileError naming the file and line.
std::vector<MarkAssignment> ReadMarksCsv(const std::filesystem::path& path);

// A PNG grid of thumbnails, each labelled with its mark and distance (and
// "dup" for duplicates), atomically.
void WriteContactSheet(const std::filesystem::path& png,
                       const std::vector<Photo>& photos,
                       const MarksResult& result, int thumb_width = 240);

}  // namespace vl::annotate
