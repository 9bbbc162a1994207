vl_test(bench_test
  SOURCES scenario_test.cc runner_test.cc gate_test.cc leave_one_out_test.cc
    peer_test.cc jobs_test.cc
  LIBS vl_bench vl_results vl_metrics vl_dataset vl_geometry)
# results.json statistics recomputed by hand from the files a run names.
vl_test(bench_statistics_test
  SOURCES statistics_test.cc
  LIBS vl_results)
# The Slurm executor against the fake scheduler of fake_slurm/.
vl_test(bench_slurm_test
  SOURCES slurm_executor_test.cc
  LIBS vl_bench vl_base)
add_dependencies(bench_slurm_test vl-bench-job)
