vl_library(vl_scoring
  SOURCES trajectory_files.cc scoring.cc
  PUBLIC_LIBS vl_metrics vl_geometry nlohmann_json::nlohmann_json
  PRIVATE_LIBS vl_base)
