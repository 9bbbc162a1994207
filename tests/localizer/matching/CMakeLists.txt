vl_test(matching_test
  SOURCES matching_test.cc
  LIBS vl_matching)
