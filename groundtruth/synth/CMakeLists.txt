# Synthetic worlds and their renderer (world, textures, renderer); calibration
# boards as a camera sees them (board_render); the dataset a world is recorded
# into: trajectories, GPS, soundtrack, video and photo encoding and dataset
# writing (dataset).
vl_library(vl_synth
  SOURCES world.cc textures.cc renderer.cc board_render.cc trajectory.cc gps.cc audio.cc
          video_writer.cc jpeg_exif.cc phone.cc dataset.cc
  PUBLIC_LIBS vl_calibration vl_geo vl_geometry vl_base Eigen3::Eigen opencv_core
  PRIVATE_LIBS vl_dataset opencv_imgproc opencv_imgcodecs opencv_aruco PkgConfig::FFMPEG
               PkgConfig::LIBEXIF spdlog::spdlog
  # Procedural textures as cv::Mat, for the world's and renderer's .cc files.
  PRIVATE_HEADERS textures.h)
# sqrt without errno, so that the per-pixel light loop vectorises.
set_source_files_properties(renderer.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
