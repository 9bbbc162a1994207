vl_test(build_tool_test
  SOURCES build_tool_test.cc
  LIBS vl_model vl_base nlohmann_json::nlohmann_json
  LABELS slow)
add_dependencies(build_tool_test vl-build vl-synth)
