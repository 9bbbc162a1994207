vl_test(base_test
  SOURCES thread_pool_test.cc file_util_test.cc stats_test.cc
  LIBS vl_base)
