vl_test(vl_catalogue_tool_test
  SOURCES vl_catalogue_test.cc
  LIBS vl_model vl_geo vl_dataset vl_geometry vl_base
  LABELS slow)
add_dependencies(vl_catalogue_tool_test vl-catalogue vl-synth vl-data)
