vl_tool(vl-localize
  SOURCES main.cc
  LIBS vl_pipeline vl_filter vl_model vl_geo vl_dataset vl_geometry vl_base
    CLI11::CLI11)
