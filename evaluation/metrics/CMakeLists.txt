vl_library(vl_metrics
  SOURCES live.cc metrics.cc trajectory_evaluation.cc timing.cc
  PUBLIC_LIBS vl_geometry vl_base Eigen3::Eigen
  PRIVATE_LIBS nlohmann_json::nlohmann_json)
