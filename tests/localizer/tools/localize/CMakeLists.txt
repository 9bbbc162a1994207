vl_test(vl_localize_tool_test
  SOURCES vl_localize_test.cc
  LIBS vl_model vl_features vl_geometry vl_base opencv_core opencv_imgproc opencv_imgcodecs
       nlohmann_json::nlohmann_json
  LABELS slow)
add_dependencies(vl_localize_tool_test vl-localize)
