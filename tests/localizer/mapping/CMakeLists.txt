vl_test(mapping_test
  SOURCES frame_selection_test.cc alignment_test.cc build_pipeline_test.cc build_stages_test.cc
    model_checks_test.cc model_repair_test.cc priors_test.cc
  LIBS vl_mapping ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
