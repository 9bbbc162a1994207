vl_library(vl_pose
  SOURCES pnp.cc correspondences.cc
  PUBLIC_LIBS vl_geometry Eigen3::Eigen
  PRIVATE_LIBS vl_base opencv_core opencv_calib3d)
