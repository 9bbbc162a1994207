vl_test(dataset_test
  SOURCES manifest_test.cc frame_source_test.cc test_video.cc landmark_passes_test.cc
  LIBS vl_dataset vl_geometry opencv_core opencv_imgcodecs opencv_videoio PkgConfig::FFMPEG)
