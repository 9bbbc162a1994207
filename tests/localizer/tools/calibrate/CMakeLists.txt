vl_test(vl_calibrate_tool_test
  SOURCES vl_calibrate_test.cc ../../calibration/board_views.cc
  LIBS vl_synth vl_calibration vl_geometry vl_base nlohmann_json::nlohmann_json opencv_core
       opencv_imgcodecs)
add_dependencies(vl_calibrate_tool_test vl-calibrate)
