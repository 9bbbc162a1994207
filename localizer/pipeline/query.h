#pragma once

// Where a query's frames come from: a dataset's query sequence, or a video
// (or image folder) with its camera.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "localizer/dataset/frame_source.h"
#include "localizer/geometry/camera.h"
#include "localizer/pipeline/localizer.h"

namespace vl {

struct Query {
  std::string source;  // Video file or image folder.
  // The query camera; its size is the frames'. Unset (width 0) for a video
  // given without a camera, until TakeModelCamera.
  Camera camera;
  FrameSourceOptions source_options;  // Frame rate and times file.
  QueryKind kind = QueryKind::kVideo;
  std::filesystem::path gps;  // The query's GPX track (a dataset's); or none.
};

// Query `name` of the dataset manifest, with the dataset's camera; stills
// when the sequence is intermittent.
Query DatasetQuery(const std::filesystem::path& manifest,
                   const std::string& name);
// A video (or image folder) and its camera.yaml; with no camera.yaml (an
// empty path) the camera is left unset for TakeModelCamera.
Query VideoQuery(const std::filesystem::path& video,
                 const std::filesystem::path& camera_yaml);

// True when the query has no camera of its own (VideoQuery without one).
bool NeedsModelCamera(const Query& query);
// Gives a query without a camera the model's (the survey camera, as the
// mapper refined it with vl-build --refine-intrinsics), turned to the
// source's upright frames when its rotation tag asks for it; a camera file
// or a dataset's camera always wins, so this is only for NeedsModelCamera.
// Throws FileError naming `model_file` when the sizes disagree.
void TakeModelCamera(const Camera& model_camera, const std::string& model_file,
                     Query* query);

// The file names of an image-folder query's frames, in frame order; empty
// for a video.
std::vector<std::string> QueryFrameNames(const Query& query);

// The query's frames. Throws FileError naming the source when its frames are
// not the camera's size.
std::unique_ptr<FrameSource> OpenQuery(const Query& query);

}  // namespace vl
