vl_test(mapping_test
  SOURCES frame_selection_test.cc alignment_test.cc
  LIBS vl_mapping ${OpenCV_LIBS})
