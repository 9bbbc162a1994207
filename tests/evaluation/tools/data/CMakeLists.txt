vl_test(vl_data_tool_test
  SOURCES vl_data_test.cc
  LIBS vl_dataset opencv_core opencv_imgcodecs)
add_dependencies(vl_data_tool_test vl-data)

vl_test(import_video_test
  SOURCES import_video_test.cc ../../../localizer/calibration/board_views.cc
  LIBS vl_synth vl_mapping vl_model vl_calibration vl_dataset vl_geometry vl_base
       nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs
  LABELS slow)
add_dependencies(import_video_test vl-data vl-synth vl-build vl-localize)
