vl_tool(vl-synth
  SOURCES vl_synth_main.cc
  LIBS vl_synth vl_base CLI11::CLI11)
# vl-synth-check: COLMAP's own pipeline on a synthetic survey against its exact
# ground truth.
vl_tool(vl-synth-check
  SOURCES vl_synth_check_main.cc
  LIBS vl_sfm vl_dataset vl_geometry vl_base CLI11::CLI11 opencv_core opencv_imgcodecs
       opencv_videoio)
