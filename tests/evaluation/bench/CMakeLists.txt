vl_test(bench_test
  SOURCES scenario_test.cc runner_test.cc gate_test.cc
  LIBS vl_bench vl_metrics vl_geometry)
