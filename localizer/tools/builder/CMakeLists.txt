vl_tool(vl-build
  SOURCES main.cc
  LIBS vl_mapping vl_model vl_base CLI11::CLI11)

vl_tool(vl-build-bench
  SOURCES bench_main.cc
  LIBS vl_mapping vl_model vl_sfm vl_dataset vl_base CLI11::CLI11 nlohmann_json::nlohmann_json
       ${OpenCV_LIBS})
