vl_test(dataset_test
  SOURCES manifest_test.cc frame_source_test.cc
  LIBS vl_dataset opencv_core opencv_imgcodecs opencv_videoio)
