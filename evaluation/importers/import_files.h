#pragma once

#include <filesystem>

namespace vl {

// `target` as a symlink to `source` (absolute), or a copy of it (a folder
// recursively); throws FileError naming the target.
void LinkOrCopy(const std::filesystem::path& source,
                const std::filesystem::path& target, bool copy);

}  // namespace vl
