vl_tool(vl-annotate
  SOURCES main.cc bench.cc interactive.cc
  LIBS vl_annotate vl_model vl_dataset vl_geometry vl_base CLI11::CLI11 spdlog::spdlog
       opencv_core opencv_imgproc opencv_videoio opencv_highgui)
