#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "localizer/features/keypoints.h"
#include "localizer/geometry/camera.h"
#include "localizer/matching/matching.h"

namespace vl {

// COLMAP 3.8 pair ids: image_id1 * 2147483647 + image_id2 with id1 < id2.
constexpr long long kColmapMaxImageId = 2147483647;
long long ColmapPairId(int image_id1, int image_id2);  // Orders the ids.

// A vl camera in COLMAP's terms, the smallest model that holds it: PINHOLE;
// RADIAL for OPENCV with fx == fy and only k1 k2; OPENCV; FULL_OPENCV when
// k3 or the rational terms k4 k5 k6 are set (COLMAP's OPENCV has neither);
// OPENCV_FISHEYE. The
// principal point is shifted by +0.5 px (COLMAP puts pixel centres at .5, vl at
// integers). The one conversion used for databases and for COLMAP's command
// lines.
struct ColmapCamera {
  int model_id = 1;                    // COLMAP's CameraModelId.
  std::string model_name = "PINHOLE";  // COLMAP's model name.
  std::vector<double> params;          // In COLMAP's order for the model.
  // Comma-separated, round-trip precision: --ImageReader.camera_params.
  std::string ParamsString() const;
};
ColmapCamera ToColmapCamera(const Camera& camera);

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
