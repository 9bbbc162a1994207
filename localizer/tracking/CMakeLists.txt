vl_library(vl_tracking
  SOURCES klt_tracker.cc
  PUBLIC_LIBS vl_base Eigen3::Eigen
  PRIVATE_LIBS opencv_core opencv_imgproc opencv_video)
