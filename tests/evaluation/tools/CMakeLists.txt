# Tests of each tool, one sub-folder per tool.
vl_add_layers(bench data eval)
