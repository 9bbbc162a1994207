vl_test(vl_annotate_tool_test
  SOURCES vl_annotate_test.cc
  LIBS vl_model vl_base)
add_dependencies(vl_annotate_tool_test vl-annotate)
