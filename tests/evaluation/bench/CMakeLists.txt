vl_test(bench_test
  SOURCES scenario_test.cc runner_test.cc gate_test.cc leave_one_out_test.cc
    peer_test.cc jobs_test.cc
  LIBS vl_bench vl_results vl_metrics vl_dataset vl_geometry)
# results.json statistics recomputed by hand from the files a run names.
vl_test(bench_statistics_test
  SOURCES statistics_test.cc
  LIBS vl_results)
# The Slurm executor against a real single-node Slurm, which slurm_test.sh
# starts around the test binary and stops (./vl.sh slurm-test). Not a
# vl_test: the binary runs only inside that script; 77 = skipped.
add_executable(slurm_sweep_test slurm_sweep_test.cc)
target_link_libraries(slurm_sweep_test PRIVATE vl_base vl_test_paths
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
add_test(NAME SlurmSweep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh
    $<TARGET_FILE:slurm_sweep_test>)
set_tests_properties(SlurmSweep PROPERTIES
  LABELS "slow;slurm" SKIP_RETURN_CODE 77 TIMEOUT 5400)
# The Slurm executor against the fake scheduler of fake_slurm/.
vl_test(bench_slurm_test
  SOURCES slurm_executor_test.cc
  LIBS vl_bench vl_base)
add_dependencies(bench_slurm_test vl-bench-job)
