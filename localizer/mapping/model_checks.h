#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/mapping/alignment.h"
#include "localizer/sfm/two_view_consistency.h"

namespace vl {

// How a built model is judged before it is written. A bent model can agree
// with most of its frame pairs (a drive mapped with a 300-frame window had
// 38 of 499 pairs disagree, under the consistency limit) and still fit its
// alignment reference well in places and metres off in others: its residuals'
// rms is then many times their median (5.76 m against 0.22 m), where a sound
// model's rms is a small multiple of its median.
struct ModelCheckOptions {
  // Alignment residuals fail when their rms exceeds this many times their
  // median (ratio, > 1)...
  double max_alignment_rms_to_median = 4.0;
  // ...and this many metres: a model aligned to millimetres passes whatever
  // the ratio (metres, >= 0)...
  double min_failing_alignment_rms_m = 0.5;
  // ...and their largest is above this many metres. Monocular drift grows
  // smoothly toward the ends of a map and can put a sound model's rms at 4x
  // its median (a drive: rms 0.57 m, median 0.14 m, at most a few metres);
  // a bend leaves a stretch metres off the fit (rms 5.76 m, median 0.22 m,
  // downstream errors to 21.7 m) (metres, >= 0).
  double min_failing_alignment_max_m = 3.0;
  // Points and descriptors left after compression: fewer, and no query can be
  // localized (counts, >= 1).
  long min_points = 1;
  long min_descriptors = 1;
  // Registered frames, as a fraction of the selected ones: a survey that
  // falls apart into sub-models leaves a model of one stretch, too little of
  // the route to be the survey's, and its alignment to the reference has
  // too few frames to show a bend ([0, 1]).
  double min_registered_fraction = 0.5;
  // Scale along the route: the aligned camera centres' spacing against the
  // reference's (survey ground truth or GPS), segment by segment. A model
  // bent by wrong matches keeps one scale in one stretch and another in the
  // next, which a single similarity cannot fit. A segment spans this much
  // reference travel (metres, > 0)...
  double scale_segment_m = 20.0;
  // ...and with a GPS reference, which errs by metres, this much (metres,
  // > 0).
  double gps_scale_segment_m = 100.0;
  // A segment fails when its scale (aligned chord / reference chord) departs
  // from the segments' median by more than this fraction of it (> 0).
  double max_segment_scale_deviation = 0.25;

  void Check() const;
};

// One check's outcome, as BUILD.json's `checks` lists them.
struct ModelCheck {
  std::string name;  // "two_view_consistency", "alignment_residuals", ...
  bool passed = true;
  double value = 0.0;  // The measured figure (the check's unit).
  double limit = 0.0;  // The bound it is held to.
  std::string detail;  // One line: what was measured against what.
  // Whether --force may write a model failing this check: not for an empty
  // model, which no query could be localized against.
  bool forceable = true;
};

struct ModelJudgement {
  std::vector<ModelCheck> checks;

  bool passed() const;
  // Every failing check is forceable (true when all passed).
  bool forceable() const;
  // The failing checks on one line, the unforceable first, "; " between:
  // "alignment_residuals: rms 5.76 m is 26.2x their median 0.22 m (limit
  // 4x, ...)"; empty when every check passed.
  std::string Failures() const;
};

// The kept mapper run's pairs against their two-view geometry.
ModelCheck CheckTwoViewConsistency(const TwoViewConsistency& consistency,
                                   const TwoViewConsistencyOptions& options);
// The alignment's residuals: rms against median. An alignment without
// residuals (none, or one control point per residual) passes.
ModelCheck CheckAlignmentResiduals(const AlignmentResult& alignment,
                                   const ModelCheckOptions& options);
// Segment scale: `aligned` and `reference` are the mapped frames' aligned
// centres and their reference positions, paired, in route order. The route
// is cut where the reference has travelled `segment_m`; each segment's scale
// is its aligned chord over its reference chord (segments whose chord is
// under half of segment_m, a turn on the spot, are skipped). Passes with
// fewer than two segments. Pure.
ModelCheck CheckSegmentScale(const std::vector<Eigen::Vector3d>& aligned,
                             const std::vector<Eigen::Vector3d>& reference,
                             double segment_m,
                             const ModelCheckOptions& options);
// A pass without a reference to measure against ("no reference track").
ModelCheck UncheckedSegmentScale(const std::string& why);

// What compression left: the model's points and descriptors. Not
// forceable: an empty model is never written.
ModelCheck CheckCompressedModel(long points, long descriptors,
                                const ModelCheckOptions& options);

// How much of the survey the model holds: registered of selected frames.
ModelCheck CheckRegisteredFrames(int registered, int selected,
                                 const ModelCheckOptions& options);

// What a built model holds, for JudgeModel.
struct ModelContents {
  long points = 0;       // After compression.
  long descriptors = 0;  // After compression.
  int registered_frames = 0;
  int selected_frames = 0;
};

// The checks of a mapped and aligned model, before compression: those a
// repair can answer (pure).
ModelJudgement JudgeMappedModel(
    const TwoViewConsistency& consistency,
    const TwoViewConsistencyOptions& consistency_options,
    const AlignmentResult& alignment, const ModelCheck& segment_scale,
    const ModelCheckOptions& options);

// Every check of a built model: JudgeMappedModel's, then the frames it
// registered and what compression left (pure).
ModelJudgement JudgeModel(const TwoViewConsistency& consistency,
                          const TwoViewConsistencyOptions& consistency_options,
                          const AlignmentResult& alignment,
                          const ModelCheck& segment_scale,
                          const ModelContents& contents,
                          const ModelCheckOptions& options);

}  // namespace vl
