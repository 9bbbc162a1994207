vl_test(annotate_test
  SOURCES clicks_test.cc pace_test.cc audio_test.cc marks_test.cc align_test.cc export_test.cc
  LIBS vl_annotate vl_dataset vl_geo PkgConfig::LIBEXIF nlohmann_json::nlohmann_json pugixml::pugixml
       opencv_core opencv_imgproc opencv_imgcodecs)
