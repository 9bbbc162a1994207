# One sub-folder per tool.
vl_add_layers(bench bench_job data eval)
