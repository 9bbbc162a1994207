vl_test(importers_test
  SOURCES importers_test.cc
  LIBS vl_importers vl_dataset vl_geometry opencv_core opencv_imgcodecs)
vl_test(importers_shared_data_test
  SOURCES shared_data_test.cc
  LIBS vl_importers vl_dataset vl_geometry
  LABELS slow)
