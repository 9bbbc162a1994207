vl_test(matching_test
  SOURCES matching_test.cc
  LIBS vl_matching)

vl_benchmark(features_matching_benchmark
  SOURCES features_matching_benchmark.cc
  LIBS vl_matching ${OpenCV_LIBS})
