#include "localizer/pipeline/query.h"

#include <spdlog/spdlog.h>

#include "localizer/base/error.h"
#include "localizer/dataset/manifest.h"

namespace vl {

Query DatasetQuery(const std::filesystem::path& manifest,
                   const std::string& name) {
  const DatasetManifest dataset = ReadDatasetManifest(manifest);
  const Sequence& sequence = dataset.Query(name);
  Query query;
  query.camera = ReadCameraYaml(dataset.camera);
  query.source = sequence.video.string();
  query.source_options.fps = sequence.fps;
  query.source_options.times = sequence.times;
  query.kind = QueryKindOf(sequence);
  query.gps = sequence.gps;
  return query;
}

Query VideoQuery(const std::filesystem::path& video,
                 const std::filesystem::path& camera_yaml) {
  Query query;
  if (!camera_yaml.empty()) query.camera = ReadCameraYaml(camera_yaml);
  query.source = video.string();
  return query;
}

bool NeedsModelCamera(const Query& query) { return query.camera.width == 0; }

void TakeModelCamera(const Camera& model_camera, const std::string& model_file,
                     Query* query) {
  const std::unique_ptr<FrameSource> source =
      OpenFrameSource(query->source, query->source_options);
  query->camera = CameraForFrames(model_camera, model_file, *source);
  spdlog::info("{}: no camera given; using {}'s ({}, fx {} px)", query->source,
               model_file,
               model_camera.source.empty() ? "survey" : model_camera.source,
               query->camera.fx);
}

std::unique_ptr<FrameSource> OpenQuery(const Query& query) {
  std::unique_ptr<FrameSource> source =
      OpenFrameSource(query.source, query.source_options);
  const Camera& camera = query.camera;
  if (source->width() != camera.width || source->height() != camera.height) {
    throw FileError(query.source,
                    "frames are " + std::to_string(source->width()) + "x" +
                        std::to_string(source->height()) +
                        " but the camera is " + std::to_string(camera.width) +
                        "x" + std::to_string(camera.height));
  }
  return source;
}

std::vector<std::string> QueryFrameNames(const Query& query) {
  std::vector<std::string> names;
  if (!std::filesystem::is_directory(query.source)) return names;
  for (const auto& file : ListImageFiles(query.source)) {
    names.push_back(file.filename().string());
  }
  return names;
}

}  // namespace vl
