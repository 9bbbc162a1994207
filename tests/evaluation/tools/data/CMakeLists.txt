vl_test(vl_data_tool_test
  SOURCES vl_data_test.cc
  LIBS vl_dataset opencv_core opencv_imgcodecs)
add_dependencies(vl_data_tool_test vl-data)
target_compile_definitions(vl_data_tool_test PRIVATE VL_DATA_TOOL="$<TARGET_FILE:vl-data>")
