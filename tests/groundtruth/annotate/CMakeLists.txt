vl_test(annotate_test
  SOURCES clicks_test.cc pace_test.cc
  LIBS vl_annotate)
