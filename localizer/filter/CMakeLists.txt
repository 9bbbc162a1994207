vl_library(vl_filter
  SOURCES pose_filter.cc
  PUBLIC_LIBS vl_geometry Eigen3::Eigen
  PRIVATE_LIBS vl_base)
