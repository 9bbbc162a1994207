vl_tool(vl-data
  SOURCES main.cc
  LIBS vl_importers vl_base CLI11::CLI11)
