# Evaluation: importers of real datasets, metrics, scoring of trajectory files, typed
# results, the benchmark runner and reports.
vl_add_layers(importers metrics scoring results bench report tools)
