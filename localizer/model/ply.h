#pragma once

#include <filesystem>

#include "localizer/model/model.h"

namespace vl {

// Writes the model's points in world coordinates as a binary little-endian
// PLY (x, y, z as float64, observations as uint32; MeshLab, CloudCompare and
// Open3D read it), plus the mapped camera centres as a second element
// `camera` when with_cameras is set. Atomic.
void WritePly(const std::filesystem::path& path, const Model& model,
              bool with_cameras = false);

}  // namespace vl
