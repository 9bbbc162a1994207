#pragma once

#include <filesystem>
#include <vector>

#include "localizer/features/keypoints.h"
#include "localizer/geometry/camera.h"
#include "localizer/matching/matching.h"

namespace vl {

// COLMAP 3.8 pair ids: image_id1 * 2147483647 + image_id2 with id1 < id2.
constexpr long long kColmapMaxImageId = 2147483647;
long long ColmapPairId(int image_id1, int image_id2);  // Orders the ids.

// Writes a COLMAP 3.8 database (tables cameras, images, keypoints, descriptors,
// matches, two_view_geometries, COLMAP's schema and blob layouts) for one
// camera shared by all images. features[i] belongs to frame_indices[i]; its
// COLMAP image_id is i + 1 and its name ImageNameForFrame(frame_indices[i]).
// Keypoints are shifted by +0.5 px (COLMAP puts pixel centres at .5), as is the
// principal point. Matches go to `matches`, verified inliers to
// `two_view_geometries` (config 2, calibrated, with E). The file is built
// beside `path` and renamed into place; throws FileError.
void WriteColmapDatabase(const std::filesystem::path& path,
                         const Camera& camera,
                         const std::vector<int>& frame_indices,
                         const std::vector<FrameFeatures>& features,
                         const std::vector<PairResult>& pairs);

}  // namespace vl
