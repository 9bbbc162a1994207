# Camera calibration from views of a flat board (vl-calibrate).
vl_library(vl_calibration
  SOURCES calibration.cc
  PUBLIC_LIBS vl_base vl_geometry vl_dataset Eigen3::Eigen
  PRIVATE_LIBS opencv_core opencv_imgproc opencv_calib3d opencv_aruco
               nlohmann_json::nlohmann_json spdlog::spdlog)
