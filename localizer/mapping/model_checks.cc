#include "localizer/mapping/model_checks.h"

#include <algorithm>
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
  CheckOption(min_points >= 1, "checks min_points must be >= 1");
  CheckOption(min_descriptors >= 1, "checks min_descriptors must be >= 1");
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
  check.value = median > 0.0 ? alignment.rms_m / median : 0.0;
  check.passed = alignment.rms_m <= options.min_failing_alignment_rms_m ||
                 (median > 0.0 && check.value <= check.limit);
  char detail[200];
  std::snprintf(detail, sizeof(detail),
                "rms %.3g m is %.1fx their median %.3g m (limit %.3gx, above "
                "an rms of %.3g m)",
                alignment.rms_m, check.value, median, check.limit,
                options.min_failing_alignment_rms_m);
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

ModelJudgement JudgeModel(const TwoViewConsistency& consistency,
                          const TwoViewConsistencyOptions& consistency_options,
                          const AlignmentResult& alignment, long points,
                          long descriptors, const ModelCheckOptions& options) {
  ModelJudgement judgement;
  judgement.checks = {CheckTwoViewConsistency(consistency, consistency_options),
                      CheckAlignmentResiduals(alignment, options),
                      CheckCompressedModel(points, descriptors, options)};
  return judgement;
}

}  // namespace vl
