vl_library(vl_bench
  SOURCES scenario.cc job.cc executor.cc jobs.cc plan.cc
    collect.cc runner.cc gate.cc leave_one_out.cc peer.cc slurm.cc
  PUBLIC_LIBS vl_results vl_scoring vl_metrics vl_dataset vl_geometry vl_base
    nlohmann_json::nlohmann_json
  PRIVATE_LIBS vl_mapping vl_sfm yaml-cpp::yaml-cpp spdlog::spdlog)
