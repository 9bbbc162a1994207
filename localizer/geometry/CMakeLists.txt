vl_library(vl_geometry
  SOURCES rigid3.cc camera.cc tum.cc trajectory_io.cc similarity.cc
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS vl_base nlohmann_json::nlohmann_json yaml-cpp::yaml-cpp Ceres::ceres spdlog::spdlog)
