vl_test(vl_eval_tool_test
  SOURCES vl_eval_test.cc
  LIBS vl_geometry vl_base nlohmann_json::nlohmann_json)
add_dependencies(vl_eval_tool_test vl-eval)
