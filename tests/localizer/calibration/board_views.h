#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "groundtruth/synth/board_render.h"
#include "localizer/geometry/rigid3.h"

namespace vl::testing {

// A fresh folder `name` under the test temp directory holding one PNG per
// pose (view_0.png, ...), as `renderer` draws the board from it.
std::filesystem::path WriteBoardViews(const std::string& name,
                                      const synth::BoardRenderer& renderer,
                                      const std::vector<Rigid3d>& poses);

}  // namespace vl::testing
