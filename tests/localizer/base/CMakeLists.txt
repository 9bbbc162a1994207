vl_test(base_test
  SOURCES thread_pool_test.cc file_util_test.cc stats_test.cc csv_test.cc cpu_affinity_test.cc
    host_info_test.cc
  LIBS vl_base)
# Apart from base_test, which CI also runs under ThreadSanitizer: these fork.
vl_test(base_process_test
  SOURCES process_test.cc
  LIBS vl_base)
