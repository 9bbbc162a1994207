# End-to-end runs of the tool (each encodes a small video with ffmpeg): slow,
# and left out of the sanitizer run; the library tests cover the same code.
vl_test(vl_annotate_tool_test
  SOURCES vl_annotate_test.cc
  LIBS vl_model vl_base
  LABELS slow)
add_dependencies(vl_annotate_tool_test vl-annotate)
