vl_tool(vl-catalogue
  SOURCES main.cc
  LIBS vl_model vl_geo vl_base CLI11::CLI11)
