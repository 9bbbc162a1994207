vl_test(results_test
  SOURCES result_json_test.cc metric_table_test.cc merge_test.cc
          run_result_test.cc
  LIBS vl_results vl_metrics)
