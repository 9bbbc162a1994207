#include "groundtruth/annotate/marks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <set>

#include <libexif/exif-data.h>
#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/base/stats.h"

namespace vl::annotate {
namespace fs = std::filesystem;

namespace {
struct ExifDataFree {
  void operator()(ExifData* d) const { exif_data_unref(d); }
};

std::string EntryText(ExifData* data, ExifTag tag) {
  ExifEntry* entry = exif_content_get_entry(data->ifd[EXIF_IFD_EXIF], tag);
  if (entry == nullptr) return "";
  char buffer[64] = {0};
  exif_entry_get_value(entry, buffer, sizeof(buffer));
  return buffer;
}

bool IsPhoto(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

// Mean absolute difference of two thumbnails normalised to zero mean and unit
// deviation, so that exposure changes between shots do not count.
double ThumbnailDifference(const Image& a, const Image& b) {
  cv::Mat fa, fb;
  AsMat(a).convertTo(fa, CV_32F);
  AsMat(b).convertTo(fb, CV_32F);
  if (fa.size() != fb.size())
    cv::resize(fb, fb, fa.size(), 0, 0, cv::INTER_AREA);
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(fa, ma, sa);
  cv::meanStdDev(fb, mb, sb);
  fa = (fa - ma[0]) / std::max(sa[0], 1e-3);
  fb = (fb - mb[0]) / std::max(sb[0], 1e-3);
  return cv::mean(cv::abs(fa - fb))[0];
}
}  // namespace

void MarksOptions::Check() const {
  CheckOption(spacing_m > 0, "marks: spacing_m must be > 0");
  CheckOption(start_mark >= 0, "marks: start_mark must be >= 0");
  for (int s : skip) CheckOption(s >= 0, "marks: skipped marks must be >= 0");
  CheckOption(duplicate_gap_ratio >= 0 && duplicate_gap_ratio < 1 &&
                  duplicate_difference >= 0,
              "marks: duplicate_gap_ratio must be in [0, 1), "
              "duplicate_difference >= 0");
  CheckOption(duplicate_relative >= 0 && duplicate_relative < 1,
              "marks: duplicate_relative must be in [0, 1)");
  CheckOption(skip_gap_ratio > 1, "marks: skip_gap_ratio must be > 1");
  CheckOption(thumbnail_width >= 8, "marks: thumbnail_width must be >= 8");
}

std::optional<double> ReadExifTime(const fs::path& path) {
  std::unique_ptr<ExifData, ExifDataFree> data(
      exif_data_new_from_file(path.c_str()));
  if (!data) return std::nullopt;
  const std::string text = EntryText(data.get(), EXIF_TAG_DATE_TIME_ORIGINAL);
  std::tm tm{};
  if (std::sscanf(text.c_str(), "%d:%d:%d %d:%d:%d", &tm.tm_year, &tm.tm_mon,
                  &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec) != 6) {
    return std::nullopt;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  double t = static_cast<double>(timegm(&tm));
  const std::string subsec =
      EntryText(data.get(), EXIF_TAG_SUB_SEC_TIME_ORIGINAL);
  if (!subsec.empty() && std::all_of(subsec.begin(), subsec.end(), ::isdigit)) {
    t += std::stod("0." + subsec);
  }
  return t;
}

std::vector<Photo> LoadPhotos(const fs::path& dir, const MarksOptions& options,
                              bool* by_exif, ThreadPool* pool) {
  options.Check();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw FileError(dir.string(), "not a folder of photos");
  std::vector<Photo> photos;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && IsPhoto(entry.path())) {
      Photo p;
      p.name = entry.path().filename().string();
      p.path = entry.path();
      photos.push_back(std::move(p));
    }
  }
  if (photos.empty())
    throw FileError(dir.string(), "no .jpg/.jpeg/.png photos");
  std::sort(photos.begin(), photos.end(),
            [](const Photo& a, const Photo& b) { return a.name < b.name; });
  auto load = [&](std::size_t i) {
    Photo& p = photos[i];
    const cv::Mat grey = cv::imread(p.path.string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty())
      throw FileError(p.path.string(), "cannot decode the image");
    const int w = options.thumbnail_width;
    const int h = std::max(
        1, static_cast<int>(std::lround(w * grey.rows / double(grey.cols))));
    cv::Mat small;
    cv::resize(grey, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    p.thumbnail = ToImage(small);
    p.time_s = ReadExifTime(p.path);
  };
  if (pool != nullptr) {
    pool->ParallelFor(0, photos.size(), load);
  } else {
    for (std::size_t i = 0; i < photos.size(); ++i) load(i);
  }
  const bool all_timed =
      std::all_of(photos.begin(), photos.end(),
                  [](const Photo& p) { return p.time_s.has_value(); });
  if (all_timed) {
    std::stable_sort(
        photos.begin(), photos.end(),
        [](const Photo& a, const Photo& b) { return *a.time_s < *b.time_s; });
  } else {
    const long missing =
        std::count_if(photos.begin(), photos.end(),
                      [](const Photo& p) { return !p.time_s.has_value(); });
    spdlog::warn(
        "marks: {} of {} photos have no EXIF DateTimeOriginal: ordering by "
        "file name "
        "(no duplicate or skip detection)",
        missing, photos.size());
    for (Photo& p : photos) p.time_s.reset();
  }
  if (by_exif != nullptr) *by_exif = all_timed;
  return photos;
}

namespace {

// What tells a duplicate photo (the same mark taken twice) from a step to the
// next mark: the typical time between photos and how alike two views of one
// mark are.
struct StepStatistics {
  double median_gap = 0.0;  // Seconds; duplicates and skips are rarer than
                            // normal steps, so the median gap is a step.
  std::vector<double> differences;  // Entry i: photo i against photo i - 1.
  double similar = 0.0;  // Below this difference two photos show one view.
};

StepStatistics MeasureSteps(const std::vector<Photo>& photos,
                            const MarksOptions& options) {
  StepStatistics st;
  std::vector<double> gaps;
  for (std::size_t i = 1; i < photos.size(); ++i) {
    if (photos[i].time_s && photos[i - 1].time_s) {
      gaps.push_back(*photos[i].time_s - *photos[i - 1].time_s);
    }
  }
  st.median_gap = MiddleValue(gaps);
  st.differences.assign(photos.size(), 0.0);
  for (std::size_t i = 1; i < photos.size(); ++i) {
    st.differences[i] =
        ThumbnailDifference(photos[i].thumbnail, photos[i - 1].thumbnail);
  }
  // Too few pairs for a median to mean anything: the absolute test only.
  st.similar = photos.size() >= 4
                   ? std::max(options.duplicate_difference,
                              options.duplicate_relative *
                                  MiddleValue({st.differences.begin() + 1,
                                               st.differences.end()}))
                   : options.duplicate_difference;
  return st;
}

// Moves `mark` past the marks listed in --skip, recording them; returns how
// many it passed.
int PassListedSkips(const std::set<int>& skip, int& mark, MarksResult& result,
                    MarkAssignment* row) {
  int listed = 0;
  while (skip.count(mark)) {
    result.skipped_marks.push_back(mark);
    if (row != nullptr) ++row->skipped_before;
    ++listed;
    ++mark;
  }
  return listed;
}

// Photo i (i > 0) against photo i - 1: the same mark again (a duplicate), or
// the next mark, with marks skipped before it when the gap is long.
void StepToPhoto(const std::vector<Photo>& photos, std::size_t i,
                 const StepStatistics& st, const std::set<int>& skip,
                 const MarksOptions& options, int& mark, MarkAssignment& row,
                 MarksResult& result) {
  const bool timed = photos[i].time_s && photos[i - 1].time_s;
  const double gap = timed ? *photos[i].time_s - *photos[i - 1].time_s : 0.0;
  const double difference = st.differences[i];
  const bool duplicate = timed &&
                         gap < options.duplicate_gap_ratio * st.median_gap &&
                         difference < st.similar;
  spdlog::debug("marks: {} gap {:.2f} s, image difference {:.3f}",
                photos[i].name, gap, difference);
  if (duplicate) {
    row.duplicate = true;
    ++result.duplicates;
    spdlog::warn(
        "marks: {} duplicates {} ({:.1f} s later, same view): same mark {}",
        photos[i].name, photos[i - 1].name, gap, mark);
    return;
  }
  ++mark;
  // Marks listed in --skip are passed over silently; a long gap skips marks
  // only if the list did not already account for them.
  const int listed = PassListedSkips(skip, mark, result, &row);
  if (!(timed && st.median_gap > 0 &&
        gap > options.skip_gap_ratio * st.median_gap)) {
    return;
  }
  const int steps = static_cast<int>(std::lround(gap / st.median_gap));
  const int extra = std::max(0, steps - 1 - listed);
  for (int k = 0; k < extra; ++k) {
    spdlog::warn(
        "marks: no photo for mark {} ({:.1f} s gap before {}, median "
        "{:.1f} s)",
        mark, gap, photos[i].name, st.median_gap);
    result.skipped_marks.push_back(mark);
    ++row.skipped_before;
    ++mark;
    PassListedSkips(skip, mark, result, &row);
  }
}

}  // namespace

MarksResult AssignMarks(const std::vector<Photo>& photos, const Polyline& path,
                        const MarksOptions& options) {
  options.Check();
  MarksResult result;
  const std::set<int> skip(options.skip.begin(), options.skip.end());
  const StepStatistics st = MeasureSteps(photos, options);
  int mark = options.start_mark;
  PassListedSkips(skip, mark, result, nullptr);
  for (std::size_t i = 0; i < photos.size(); ++i) {
    MarkAssignment row;
    row.photo = photos[i].name;
    if (i > 0) StepToPhoto(photos, i, st, skip, options, mark, row, result);
    row.mark = mark;
    row.distance_m = mark * options.spacing_m;
    if (row.distance_m > path.length() + 1e-6) ++result.beyond_path;
    row.position = path.PointAt(row.distance_m);
    result.rows.push_back(row);
  }
  if (result.beyond_path > 0) {
    spdlog::warn(
        "marks: {} photos are at marks beyond the path's end ({:.2f} m): "
        "extrapolated",
        result.beyond_path, path.length());
  }
  return result;
}

void WriteMarksCsv(const fs::path& path, const MarksResult& result) {
  CsvWriter csv({"photo", "mark", "distance_m", "x", "y", "z"});
  for (const auto& r : result.rows) {
    csv.AddRow({r.photo, std::to_string(r.mark), FormatFixed(r.distance_m, 4),
                FormatFixed(r.position.x(), 4), FormatFixed(r.position.y(), 4),
                FormatFixed(r.position.z(), 4)});
  }
  csv.Write(path);
}

std::vector<MarkAssignment> ReadMarksCsv(const fs::path& path) {
  const CsvTable table = ReadCsv(path);
  table.RequireColumns({"photo", "mark", "distance_m", "x", "y", "z"});
  std::vector<MarkAssignment> rows;
  for (const auto& row : table.rows()) {
    MarkAssignment m;
    m.photo = table.Text(row, table.Column("photo"));
    m.mark = static_cast<int>(table.Number(row, table.Column("mark")));
    m.distance_m = table.Number(row, table.Column("distance_m"));
    m.position = {table.Number(row, table.Column("x")),
                  table.Number(row, table.Column("y")),
                  table.Number(row, table.Column("z"))};
    rows.push_back(m);
  }
  return rows;
}

void WriteContactSheet(const fs::path& png, const std::vector<Photo>& photos,
                       const MarksResult& result, int thumb_width) {
  const int n = static_cast<int>(photos.size());
  if (n == 0) return;
  const int cols = std::min(n, 6);
  const int rows = (n + cols - 1) / cols;
  const int label_h = 22;
  int thumb_h = 0;
  std::vector<cv::Mat> thumbs;
  for (const Photo& p : photos) {
    cv::Mat colour = cv::imread(p.path.string(), cv::IMREAD_COLOR);
    if (colour.empty())
      throw FileError(p.path.string(), "cannot decode the image");
    const int h = std::max(1, thumb_width * colour.rows / colour.cols);
    cv::resize(colour, colour, cv::Size(thumb_width, h), 0, 0, cv::INTER_AREA);
    thumb_h = std::max(thumb_h, h);
    thumbs.push_back(colour);
  }
  cv::Mat sheet(rows * (thumb_h + label_h), cols * thumb_width, CV_8UC3,
                cv::Scalar(32, 32, 32));
  for (int i = 0; i < n; ++i) {
    const int x = (i % cols) * thumb_width,
              y = (i / cols) * (thumb_h + label_h);
    thumbs[i].copyTo(sheet(cv::Rect(x, y, thumbs[i].cols, thumbs[i].rows)));
    char label[96];
    const auto& r = result.rows.at(i);
    std::snprintf(label, sizeof(label), "mark %d  %.2f m%s%s", r.mark,
                  r.distance_m, r.duplicate ? "  dup" : "",
                  r.skipped_before > 0 ? "  (after skip)" : "");
    cv::putText(
        sheet, label, cv::Point(x + 4, y + thumb_h + 16),
        cv::FONT_HERSHEY_SIMPLEX, 0.45,
        r.duplicate ? cv::Scalar(0, 160, 255) : cv::Scalar(255, 255, 255), 1,
        cv::LINE_AA);
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", sheet, bytes))
    throw FileError(png.string(), "PNG encoding failed");
  WriteFileAtomic(png, std::string(bytes.begin(), bytes.end()));
}

}  // namespace vl::annotate
