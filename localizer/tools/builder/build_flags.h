#pragma once

// The flags vl-build and vl-build-bench share: how frames are selected,
// matched and mapped. Each default is the option's value when added.
#include <string>

#include <CLI/CLI.hpp>

#include "localizer/mapping/build_pipeline.h"

namespace vl {

// --frame-step, --window, the window's budget schedule, --max-features,
// --sift-contrast,
// --mapper-init and --max-disagreeing-fraction. --mapper-init's text goes to
// `mapper_init`, for SetMapperInitialPairs once the command line is parsed.
inline void AddBuildFlags(CLI::App* app, BuildOptions* options,
                          std::string* mapper_init) {
  WindowSchedule& schedule = options->matching.schedule;
  app->add_option("--frame-step", options->selection.frame_step,
                  "Use every K-th frame")
      ->capture_default_str();
  app->add_option("--window", schedule.window,
                  "Largest frame gap matched (video frames)")
      ->capture_default_str();
  app->add_option("--full-gap-frames", schedule.full_gap_frames,
                  "Pairs up to this gap keep every match (video frames)")
      ->capture_default_str();
  app->add_option("--start-budget", schedule.start_budget,
                  "Matches kept just beyond --full-gap-frames (falls "
                  "linearly to --min-budget at --window)")
      ->capture_default_str();
  app->add_option("--min-budget", schedule.min_budget,
                  "Matches kept at the window's edge")
      ->capture_default_str();
  app->add_option("--max-features", options->sift.max_features,
                  "SIFT keypoints per frame")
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
  app->add_option("--max-disagreeing-fraction",
                  options->consistency.max_disagreeing_fraction,
                  "A model agrees when at most this fraction of its frame "
                  "pairs disagree with their two-view poses")
      ->capture_default_str();
}

// What AddBuildFlags leaves for after parsing: --mapper-init's settings into
// the options, and the matching schedule fitted to --window.
inline void ApplyBuildFlags(const std::string& mapper_init,
                            BuildOptions* options) {
  SetMapperInitialPairs(mapper_init, options);
  options->matching.schedule.FitToWindow();
}

}  // namespace vl
