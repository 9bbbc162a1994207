vl_library(vl_annotate
  SOURCES audio.cc clicks.cc path.cc pace.cc marks.cc align.cc export.cc
  PUBLIC_LIBS vl_geo vl_geometry vl_base Eigen3::Eigen
  PRIVATE_LIBS vl_dataset
               spdlog::spdlog PkgConfig::FFMPEG PkgConfig::LIBEXIF nlohmann_json::nlohmann_json
               pugixml::pugixml opencv_core opencv_imgproc opencv_imgcodecs)
