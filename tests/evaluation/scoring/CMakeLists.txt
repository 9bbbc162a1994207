vl_test(scoring_test
  SOURCES scoring_test.cc
  LIBS vl_scoring nlohmann_json::nlohmann_json)
# The 10,000-pose trajectory of vl-eval's speed target (docs/evaluation.md).
vl_benchmark(scoring_benchmark
  SOURCES scoring_benchmark.cc
  LIBS vl_scoring)
