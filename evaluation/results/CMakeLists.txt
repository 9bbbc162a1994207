# The typed results of a sweep (RunResult, ScenarioResult), their JSON form
# (results.json), the table of metric definitions and the one evaluator.
vl_library(vl_results
  SOURCES run_result.cc result_json.cc metric_table.cc evaluate.cc merge.cc provenance.cc
  PUBLIC_LIBS vl_scoring vl_metrics vl_base nlohmann_json::nlohmann_json
  PRIVATE_LIBS vl_geometry)
