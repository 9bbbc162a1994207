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
  Camera camera;       // The query camera; its size is the frames'.
  FrameSourceOptions source_options;  // Frame rate and times file.
  QueryKind kind = QueryKind::kVideo;
  std::filesystem::path gps;  // The query's GPX track (a dataset's); or none.
};

// Query `name` of the dataset manifest, with the dataset's camera; stills
// when the sequence is intermittent.
Query DatasetQuery(const std::filesystem::path& manifest,
                   const std::string& name);
// A video (or image folder) and its camera.yaml.
Query VideoQuery(const std::filesystem::path& video,
                 const std::filesystem::path& camera_yaml);

// The file names of an image-folder query's frames, in frame order; empty
// for a video.
std::vector<std::string> QueryFrameNames(const Query& query);

// The query's frames. Throws FileError naming the source when its frames are
// not the camera's size.
std::unique_ptr<FrameSource> OpenQuery(const Query& query);

}  // namespace vl
