#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "groundtruth/synth/world.h"
#include "localizer/base/image.h"
#include "localizer/base/thread_pool.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl::synth {

// What differs between recording days. The survey and `same-day` use the
// defaults; `different-day` changes illumination and some content.
struct Appearance {
  double gain = 1.0;                    // Multiplies linear radiance.
  double gamma = 1.0;                   // Extra display gamma (1 = none).
  double color_temperature_k = 6500.0;  // White balance of the light, kelvin.
  Eigen::Vector3d sun_direction{0.3, -0.4,
                                0.87};  // Unit, towards the sun (street).
  bool alternate_content = false;       // Swapped posters, an added occluder.
};

struct RenderOptions {
  int supersample =
      1;  // Samples per pixel per axis on top of texture filtering.
  double noise_sigma = 2.0;  // Read noise, 8-bit digital numbers (std dev).
  double shot_noise = 0.02;  // Shot noise: sigma^2 = shot_noise * value (DN).
  // Fraction of the path between the shutter-open and -close poses handed to
  // Render that is blurred (centred on the frame's pose); with poses a frame
  // interval apart, the fraction of the interval the shutter is open. [0, 1].
  double motion_blur = 0.5;
  void Check() const;
};

// Where the camera is while one frame (or one band of its rows) is exposed:
// the pose it depicts (mid exposure) and the poses at the shutter's opening
// and closing, which bound the motion blur (the same pose for none).
struct ExposurePose {
  Rigid3d world_from_cam;
  Rigid3d shutter_open;
  Rigid3d shutter_close;
};

// Renders frames of a world: perspective, z-buffered, anti-aliased texture
// sampling, with exposure, sensor noise and motion blur. Stateless per frame
// and reentrant; frames are parallelised over image rows on the pool.
class Renderer {
 public:
  Renderer(const World& world, const RenderOptions& options);

  // One BGR frame. The pose is the exact pose the frame depicts (at mid
  // exposure); `world_from_cam_shutter_open`/close bound the motion blur (pass
  // the same pose for none). `noise_seed` makes the sensor noise
  // deterministic per frame.
  Image Render(const Camera& camera, const Rigid3d& world_from_cam,
               const Rigid3d& world_from_cam_shutter_open,
               const Rigid3d& world_from_cam_shutter_close,
               const Appearance& appearance, uint64_t noise_seed,
               ThreadPool* pool) const;

  // A rolling-shutter frame: the rows split top to bottom into
  // bands.size() bands of equal height (to a row), band k exposed at
  // bands[k]. One band renders exactly as Render does.
  Image RenderRollingShutter(const Camera& camera,
                             const std::vector<ExposurePose>& bands,
                             const Appearance& appearance, uint64_t noise_seed,
                             ThreadPool* pool) const;

 private:
  const World& world_;
  RenderOptions options_;
};

}  // namespace vl::synth
