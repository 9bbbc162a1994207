vl_library(vl_matching
  SOURCES matching.cc
  PUBLIC_LIBS Eigen3::Eigen vl_base vl_geometry vl_features
  PRIVATE_LIBS ${OpenCV_LIBS} spdlog::spdlog)
