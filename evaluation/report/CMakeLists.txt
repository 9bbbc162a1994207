vl_library(vl_report
  SOURCES report.cc
  PUBLIC_LIBS vl_base nlohmann_json::nlohmann_json
  PRIVATE_LIBS vl_bench vl_metrics spdlog::spdlog)
