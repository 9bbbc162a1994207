vl_tool(vl-bench-job
  SOURCES main.cc
  LIBS vl_bench vl_base CLI11::CLI11 nlohmann_json::nlohmann_json)
