vl_library(vl_dataset
  SOURCES manifest.cc frame_source.cc video_file.cc ffmpeg_handles.cc landmark_passes.cc
  PUBLIC_LIBS vl_geo vl_geometry vl_base PkgConfig::FFMPEG
  PRIVATE_LIBS yaml-cpp::yaml-cpp spdlog::spdlog opencv_core opencv_imgproc opencv_imgcodecs
               opencv_videoio)
