#pragma once

#include <filesystem>
#include <vector>

#include "groundtruth/annotate/clicks.h"

namespace vl::annotate {

// Plays the video in a window; each press of space or Enter records a click
// at the displayed frame's time (frame_index / fps). q or Esc stops.
std::vector<Click> RecordClicksInteractively(
    const std::filesystem::path& video);

}  // namespace vl::annotate
