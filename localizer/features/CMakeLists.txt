vl_library(vl_features
  SOURCES sift.cc
  PUBLIC_LIBS Eigen3::Eigen vl_base
  PRIVATE_LIBS ${OpenCV_LIBS})
