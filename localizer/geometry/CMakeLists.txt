vl_library(vl_geometry
  SOURCES rigid3.cc camera.cc tum.cc similarity.cc
  PUBLIC_LIBS Eigen3::Eigen vl_base
  PRIVATE_LIBS yaml-cpp::yaml-cpp Ceres::ceres spdlog::spdlog)
