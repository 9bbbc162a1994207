vl_library(vl_metrics
  SOURCES metrics.cc trajectory_evaluation.cc timing.cc
  PUBLIC_LIBS vl_geometry vl_base
  PRIVATE_LIBS nlohmann_json::nlohmann_json)
