#include "tests/localizer/calibration/board_views.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace vl::testing {

std::filesystem::path WriteBoardViews(const std::string& name,
                                      const synth::BoardRenderer& renderer,
                                      const std::vector<Rigid3d>& poses) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("vl_calibration_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    cv::imwrite((dir / ("view_" + std::to_string(i) + ".png")).string(),
                renderer.Render(poses[i]));
  }
  return dir;
}

}  // namespace vl::testing
