# End-to-end runs of the tool (each encodes a small video with ffmpeg): slow,
# and left out of the sanitizer run; the library tests cover the same code.
vl_test(vl_annotate_tool_test
  SOURCES vl_annotate_test.cc
  LIBS vl_model vl_base
  LABELS slow)
add_dependencies(vl_annotate_tool_test vl-annotate)
# vl-build and vl-annotate on the same control-points files.
vl_test(control_points_tools_test
  SOURCES control_points_tools_test.cc
  LIBS vl_geometry vl_base)
add_dependencies(control_points_tools_test vl-build vl-annotate)
# Clicks on a vl-synth --phone walk (variable frame rate): every click and
# ground-truth time against the synthesizer's truth.
vl_test(phone_clicks_test
  SOURCES phone_clicks_test.cc
  LIBS vl_geometry vl_base
  LABELS slow)
add_dependencies(phone_clicks_test vl-synth vl-annotate)
