vl_test(calibration_test
  SOURCES calibration_test.cc board_views.cc
  LIBS vl_synth vl_calibration vl_dataset vl_geometry opencv_core opencv_imgcodecs)
