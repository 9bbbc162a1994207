vl_test(metrics_test
  SOURCES live_test.cc metrics_test.cc trajectory_evaluation_test.cc evo_data_test.cc
    timing_test.cc
  LIBS vl_metrics)
