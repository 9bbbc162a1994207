vl_tool(vl-eval
  SOURCES main.cc
  LIBS vl_report vl_results vl_scoring vl_base CLI11::CLI11 nlohmann_json::nlohmann_json)
