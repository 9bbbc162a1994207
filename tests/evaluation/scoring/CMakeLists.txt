vl_test(scoring_test
  SOURCES scoring_test.cc
  LIBS vl_scoring nlohmann_json::nlohmann_json)
