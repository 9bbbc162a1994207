vl_test(filter_test
  SOURCES pose_filter_test.cc
  LIBS vl_filter)
vl_benchmark(filter_benchmark
  SOURCES pose_filter_benchmark.cc
  LIBS vl_filter)
