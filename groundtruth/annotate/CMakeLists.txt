vl_library(vl_annotate
  SOURCES csv.cc audio.cc clicks.cc path.cc pace.cc
  PUBLIC_LIBS vl_geometry vl_base Eigen3::Eigen
  PRIVATE_LIBS spdlog::spdlog PkgConfig::FFMPEG)
