vl_test(vl_bench_tool_test
  SOURCES vl_bench_tool_test.cc
  LIBS vl_bench)
# Runs the vl-bench binary.
add_dependencies(vl_bench_tool_test vl-bench)
