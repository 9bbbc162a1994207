vl_tool(vl-calibrate
  SOURCES main.cc
  LIBS vl_calibration vl_dataset vl_geometry vl_base CLI11::CLI11)
