vl_library(vl_pose
  SOURCES pnp.cc correspondences.cc
  PUBLIC_LIBS vl_base vl_geometry Eigen3::Eigen
  PRIVATE_LIBS opencv_core opencv_calib3d spdlog::spdlog)
