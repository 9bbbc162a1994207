vl_test(vl_synth_cli_test
  SOURCES vl_synth_cli_test.cc
  LIBS vl_dataset vl_geo vl_geometry vl_base
  LABELS slow)
add_dependencies(vl_synth_cli_test vl-synth vl-synth-check)
