vl_tool(vl-localize
  SOURCES main.cc
  LIBS vl_pipeline vl_model vl_dataset vl_geometry vl_base CLI11::CLI11)
