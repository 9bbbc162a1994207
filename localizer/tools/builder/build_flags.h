#pragma once

// The flags vl-build and vl-build-bench share: how frames are selected,
// matched and mapped. Each default is the option's value when added.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "localizer/mapping/build_pipeline.h"

namespace vl {

// The flags ApplyBuildFlags completes once the command line is parsed: the
// window limits as given (unset: not given) and --mapper-init's text.
struct BuildFlagValues {
  std::optional<int> window;       // Video frames.
  std::optional<double> window_s;  // Seconds.
  std::optional<double> window_m;  // Metres of travel.
  std::string mapper_init;
};

// --frame-step, the window (--window, --window-s, --window-m), its budget
// schedule and neighbour floor, --max-features, --sift-tile-px,
// --sift-contrast, --ratio, --mapper-init, --max-disagreeing-fraction,
// --prior-sigma-m and --repair-rounds.
inline void AddBuildFlags(CLI::App* app, BuildOptions* options,
                          BuildFlagValues* given) {
  WindowSchedule& schedule = options->matching.schedule;
  std::string* mapper_init = &given->mapper_init;
  app->add_option("--frame-step", options->selection.frame_step,
                  "Use every K-th frame")
      ->capture_default_str();
  app->add_option("--window", given->window,
                  "Largest gap matched, video frames (giving any of "
                  "--window, --window-s, --window-m replaces the default "
                  "window by the limits given)");
  app->add_option("--window-s", given->window_s,
                  "Largest gap matched, seconds of video");
  app->add_option("--window-m", given->window_m,
                  "Largest gap matched, metres of travel (from the survey's "
                  "ground truth, priors or GPS)");
  app->add_option("--full-gap-frames", schedule.full_gap_frames,
                  "Pairs up to this gap keep every match (video frames)")
      ->capture_default_str();
  app->add_option("--full-gap-s", schedule.full_gap_s,
                  "Pairs up to this gap keep every match (seconds)")
      ->capture_default_str();
  app->add_option("--full-gap-m", schedule.full_gap_m,
                  "Pairs up to this gap keep every match (metres of travel)")
      ->capture_default_str();
  app->add_option("--start-budget", schedule.start_budget,
                  "Matches kept just beyond --full-gap-frames (falls "
                  "linearly to --min-budget at --window)")
      ->capture_default_str();
  app->add_option("--min-budget", schedule.min_budget,
                  "Matches kept at the window's edge")
      ->capture_default_str();
  app->add_option("--min-full-neighbours", schedule.min_full_neighbours,
                  "However far apart the frames, each keeps every match with "
                  "this many nearest selected frames on each side")
      ->capture_default_str();
  app->add_option("--min-neighbours", schedule.min_neighbours,
                  "However far apart the frames, each is matched (at least "
                  "--min-budget matches) with this many nearest selected "
                  "frames on each side")
      ->capture_default_str();
  app->add_option("--max-features", options->sift.max_features,
                  "SIFT keypoints per frame")
      ->capture_default_str();
  app->add_option("--sift-tile-px", options->sift.tile_size_px,
                  "SIFT on tiles of this side, pixels (0 = whole frames; the "
                  "frames are extracted in parallel either way)")
      ->capture_default_str();
  app->add_option("--ratio", options->matching.descriptor.ratio,
                  "Lowe's ratio test of the frame pairs' matches (best < "
                  "ratio x second best; the reference work's 0.7)")
      ->capture_default_str();
  app->add_option("--sift-contrast", options->sift.contrast_threshold,
                  "SIFT contrast threshold (OpenCV's; COLMAP's default "
                  "detects as much as 0.02)")
      ->capture_default_str();
  *mapper_init = MapperInitialPairsText(*options);
  app->add_option(
         "--mapper-init", *mapper_init,
         "COLMAP initial-pair settings FORWARD:ANGLE (init_max_forward_"
         "motion:init_min_tri_angle, degrees), tried in order until a model "
         "agrees with the frame pairs' own geometry")
      ->capture_default_str();
  app->add_option("--prior-sigma-m", options->prior_sigma_m,
                  "Standard deviation of each --priors position without its "
                  "own (a TUM sigma column, a GPX fix's accuracy or hdop), "
                  "metres; default by source: TUM 0.05 (survey-grade), GPX 5 "
                  "(consumer GPS)");
  app->add_option("--max-disagreeing-fraction",
                  options->consistency.max_disagreeing_fraction,
                  "A model agrees when at most this fraction of its frame "
                  "pairs disagree with their two-view poses")
      ->capture_default_str();
  app->add_option("--repair-rounds", options->repair.max_rounds,
                  "A model failing its checks is mapped again this many times "
                  "at most, without the pairs that disagree with it (or with "
                  "the window narrowed short of them), before it is refused "
                  "(0: refused at once)")
      ->capture_default_str();
}

// What AddBuildFlags leaves for after parsing: --mapper-init's settings into
// the options; the window limits given replace the default ones, and each
// full gap is clamped to its window.
inline void ApplyBuildFlags(const BuildFlagValues& given,
                            BuildOptions* options) {
  SetMapperInitialPairs(given.mapper_init, options);
  WindowSchedule& schedule = options->matching.schedule;
  if (given.window || given.window_s || given.window_m) {
    schedule.window = given.window.value_or(0);
    schedule.window_s = given.window_s.value_or(0.0);
    schedule.window_m = given.window_m.value_or(0.0);
  }
  schedule.FitToWindow();
}

}  // namespace vl
