#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "groundtruth/synth/phone.h"
#include "groundtruth/synth/renderer.h"
#include "groundtruth/synth/world.h"
#include "localizer/base/image.h"
#include "localizer/base/progress.h"
#include "localizer/base/thread_pool.h"
#include "localizer/geometry/rigid3.h"

namespace vl::synth {

// Everything `vl-synth` writes into one dataset folder (docs/dataset.md):
// camera.yaml, dataset.yaml, the survey and query videos with TUM ground truth,
// GPS, control points, landmarks, the chalk-mark photos and the click truth.
struct DatasetOptions {
  WorldType world = WorldType::kStreet;
  uint64_t seed = 1;       // Everything random derives from it.
  double length_m = 60.0;  // World (street or room) length, metres.
  int width = 1280;        // Video and photo width, pixels (even).
  int height = 720;        // Video and photo height, pixels (even).
  double fps = 30.0;       // Video frame rate, frames per second.
  double hfov_deg = 64.0;  // Horizontal field of view, degrees.
  bool vehicle = false;    // Drive (about 10 m/s) instead of walking.
  // Street only: the aliased street (WorldOptions::aliased), its facades
  // repeating every 10 m.
  bool aliased = false;
  bool force = false;  // Overwrite an existing dataset in the folder.
  // Only the survey (video, ground truth, GPS) and the static files, for
  // checks of the survey alone; its frames equal those of a full run.
  bool survey_only = false;
  int crf = 23;           // x264 quality of the videos (lower = better).
  int jpeg_quality = 92;  // Quality of the chalk-mark photos, 1-100.
  double mark_spacing_m = 1.524;  // Chalk-mark spacing (5 ft), metres.
  // Sensor noise and supersampling; the shutter is open for a quarter of the
  // frame interval, a phone's daylight exposure (about 1/120 s at 30 fps).
  RenderOptions render{.motion_blur = 0.25};
  // A hand-held phone's recording (`--phone`): the videos portrait, on a
  // variable frame rate, through a distorted lens and a rolling shutter,
  // with auto-exposure and a phone's bit rate; the GPS log on its own clock;
  // a calibration video; camera.yaml only the nominal camera (the true one
  // in camera_true.yaml). PhoneOptions's exposure replaces render's blur.
  bool phone = false;
  PhoneOptions phone_options;
  void Check() const;  // Throws ConfigError.
};

// The small preset for tests: about 640x360, a 15 m world, 10 fps.
void ApplyQuickPreset(DatasetOptions* options);

// Called for every rendered image (in order, from the generating thread)
// with the pose exactly as handed to the renderer. `sequence` is "survey",
// "same-day", "different-day" or "marks"; `index` counts from 0.
using FrameHook =
    std::function<void(const std::string& sequence, long index,
                       const Rigid3d& world_from_cam, const Image& image)>;

struct DatasetResult {
  std::filesystem::path manifest;  // dataset.yaml (absolute).
  long frames = 0;                 // Video frames rendered (all videos).
  long photos = 0;                 // Chalk-mark photos written.
  double seconds = 0.0;            // Wall time, seconds.
};

// Generates the dataset in `out_dir` (created if needed). Throws FileError if
// the folder already holds a dataset and !options.force, or is unwritable.
DatasetResult GenerateDataset(const DatasetOptions& options,
                              const std::filesystem::path& out_dir,
                              ThreadPool* pool,
                              const ProgressCallback& progress = {},
                              const FrameHook& hook = {});

}  // namespace vl::synth
