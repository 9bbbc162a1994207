#include "localizer/mapping/model_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "localizer/base/error.h"

namespace vl {

namespace {

std::string Percent(double fraction) {
  char text[64];
  std::snprintf(text, sizeof(text), " (limit %.0f%% of the pairs)",
                100.0 * fraction);
  return text;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

void ModelCheckOptions::Check() const {
  CheckOption(max_alignment_rms_to_median > 1.0,
              "checks max_alignment_rms_to_median must be > 1");
  CheckOption(min_failing_alignment_rms_m >= 0.0,
              "checks min_failing_alignment_rms_m must be >= 0");
  CheckOption(min_failing_alignment_max_m >= 0.0,
              "checks min_failing_alignment_max_m must be >= 0");
  CheckOption(min_points >= 1, "checks min_points must be >= 1");
  CheckOption(min_descriptors >= 1, "checks min_descriptors must be >= 1");
  CheckOption(min_registered_fraction >= 0.0 && min_registered_fraction <= 1.0,
              "checks min_registered_fraction must be in [0, 1]");
  CheckOption(scale_segment_m > 0.0 && gps_scale_segment_m > 0.0,
              "checks scale segments must be > 0 m");
  CheckOption(max_segment_scale_deviation > 0.0,
              "checks max_segment_scale_deviation must be > 0");
}

bool ModelJudgement::passed() const {
  return std::all_of(checks.begin(), checks.end(),
                     [](const ModelCheck& c) { return c.passed; });
}

bool ModelJudgement::forceable() const {
  return std::all_of(checks.begin(), checks.end(), [](const ModelCheck& c) {
    return c.passed || c.forceable;
  });
}

std::string ModelJudgement::Failures() const {
  std::string text;
  for (const bool forceable : {false, true}) {
    for (const ModelCheck& c : checks) {
      if (c.passed || c.forceable != forceable) continue;
      if (!text.empty()) text += "; ";
      text += c.name + ": " + c.detail;
    }
  }
  return text;
}

ModelCheck CheckTwoViewConsistency(const TwoViewConsistency& consistency,
                                   const TwoViewConsistencyOptions& options) {
  ModelCheck check;
  check.name = "two_view_consistency";
  check.passed = consistency.consistent;
  check.value = consistency.DisagreeingFraction();
  check.limit = options.max_disagreeing_fraction;
  check.detail = consistency.Summary() + Percent(check.limit);
  return check;
}

ModelCheck CheckAlignmentResiduals(const AlignmentResult& alignment,
                                   const ModelCheckOptions& options) {
  ModelCheck check;
  check.name = "alignment_residuals";
  check.limit = options.max_alignment_rms_to_median;
  const double median = Median(alignment.residuals_m);
  if (alignment.residuals_m.empty()) {
    check.detail = "no residuals (alignment " + alignment.method + ")";
    return check;
  }
  const double largest = *std::max_element(alignment.residuals_m.begin(),
                                           alignment.residuals_m.end());
  check.value = median > 0.0 ? alignment.rms_m / median : 0.0;
  check.passed = alignment.rms_m <= options.min_failing_alignment_rms_m ||
                 largest <= options.min_failing_alignment_max_m ||
                 (median > 0.0 && check.value <= check.limit);
  char detail[240];
  std::snprintf(detail, sizeof(detail),
                "rms %.3g m is %.1fx their median %.3g m, the largest %.3g m "
                "(limit %.3gx, with an rms above %.3g m and the largest above "
                "%.3g m)",
                alignment.rms_m, check.value, median, largest, check.limit,
                options.min_failing_alignment_rms_m,
                options.min_failing_alignment_max_m);
  check.detail = detail;
  return check;
}

namespace {

// A segment of the route: its first and last pair and its scale.
struct Segment {
  std::size_t first = 0;
  std::size_t last = 0;
  double scale = 0.0;
  double start_m = 0.0;  // Reference travel at its start, metres.
};

std::vector<Segment> CutSegments(const std::vector<Eigen::Vector3d>& aligned,
                                 const std::vector<Eigen::Vector3d>& reference,
                                 double segment_m) {
  std::vector<Segment> segments;
  double travelled = 0.0, segment_start = 0.0;
  std::size_t first = 0;
  for (std::size_t i = 1; i < reference.size(); ++i) {
    travelled += (reference[i] - reference[i - 1]).norm();
    if (travelled - segment_start < segment_m) continue;
    const double chord = (reference[i] - reference[first]).norm();
    if (chord >= 0.5 * segment_m) {
      segments.push_back(Segment{first, i,
                                 (aligned[i] - aligned[first]).norm() / chord,
                                 segment_start});
    }
    first = i;
    segment_start = travelled;
  }
  return segments;
}

}  // namespace

ModelCheck UncheckedSegmentScale(const std::string& why) {
  ModelCheck check;
  check.name = "segment_scale";
  check.detail = why;
  return check;
}

ModelCheck CheckSegmentScale(const std::vector<Eigen::Vector3d>& aligned,
                             const std::vector<Eigen::Vector3d>& reference,
                             double segment_m,
                             const ModelCheckOptions& options) {
  CheckOption(aligned.size() == reference.size(),
              "segment scale: aligned and reference centres must pair up");
  ModelCheck check = UncheckedSegmentScale("");
  check.limit = options.max_segment_scale_deviation;
  const std::vector<Segment> segments =
      CutSegments(aligned, reference, segment_m);
  char detail[240];
  if (segments.size() < 2) {
    std::snprintf(detail, sizeof(detail),
                  "%zu segments of %.3g m of reference travel: too few to "
                  "compare",
                  segments.size(), segment_m);
    check.detail = detail;
    return check;
  }
  std::vector<double> scales;
  for (const Segment& s : segments) scales.push_back(s.scale);
  const double median = Median(scales);
  int failing = 0;
  const Segment* worst = &segments.front();
  for (const Segment& s : segments) {
    const double deviation = std::abs(s.scale / median - 1.0);
    if (deviation > check.limit) ++failing;
    if (deviation >= std::abs(worst->scale / median - 1.0)) worst = &s;
  }
  check.value = std::abs(worst->scale / median - 1.0);
  check.passed = failing == 0;
  std::snprintf(detail, sizeof(detail),
                "%d of %zu segments of %.3g m depart from the median scale by "
                "more than %.0f%%; the worst, from %.0f m, by %.0f%% (%.3g "
                "against %.3g)",
                failing, segments.size(), segment_m, 100.0 * check.limit,
                worst->start_m, 100.0 * check.value, worst->scale, median);
  check.detail = detail;
  return check;
}

ModelCheck CheckCompressedModel(long points, long descriptors,
                                const ModelCheckOptions& options) {
  ModelCheck check;
  check.name = "points_after_compression";
  check.forceable = false;
  check.value = static_cast<double>(std::min(points, descriptors));
  check.limit = static_cast<double>(std::max(options.min_points, 1L));
  check.passed =
      points >= options.min_points && descriptors >= options.min_descriptors;
  check.detail = std::to_string(points) + " points and " +
                 std::to_string(descriptors) + " descriptors left (at least " +
                 std::to_string(options.min_points) + " and " +
                 std::to_string(options.min_descriptors) + " needed)";
  return check;
}

ModelCheck CheckRegisteredFrames(int registered, int selected,
                                 const ModelCheckOptions& options) {
  ModelCheck check;
  check.name = "registered_frames";
  check.value = selected > 0 ? static_cast<double>(registered) / selected : 0.0;
  check.limit = options.min_registered_fraction;
  check.passed = check.value >= options.min_registered_fraction;
  char detail[160];
  std::snprintf(detail, sizeof(detail),
                "%d of %d selected frames registered (%.0f%%; at least %.0f%% "
                "needed)",
                registered, selected, 100.0 * check.value,
                100.0 * options.min_registered_fraction);
  check.detail = detail;
  return check;
}

ModelJudgement JudgeMappedModel(
    const TwoViewConsistency& consistency,
    const TwoViewConsistencyOptions& consistency_options,
    const AlignmentResult& alignment, const ModelCheck& segment_scale,
    const ModelCheckOptions& options) {
  ModelJudgement judgement;
  judgement.checks = {CheckTwoViewConsistency(consistency, consistency_options),
                      CheckAlignmentResiduals(alignment, options),
                      segment_scale};
  return judgement;
}

ModelJudgement JudgeModel(const TwoViewConsistency& consistency,
                          const TwoViewConsistencyOptions& consistency_options,
                          const AlignmentResult& alignment,
                          const ModelCheck& segment_scale,
                          const ModelContents& contents,
                          const ModelCheckOptions& options) {
  ModelJudgement judgement = JudgeMappedModel(
      consistency, consistency_options, alignment, segment_scale, options);
  judgement.checks.push_back(CheckRegisteredFrames(
      contents.registered_frames, contents.selected_frames, options));
  judgement.checks.push_back(
      CheckCompressedModel(contents.points, contents.descriptors, options));
  return judgement;
}

}  // namespace vl
