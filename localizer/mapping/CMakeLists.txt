# Model building: frame selection, alignment and the vl-build pipeline
# (build_pipeline.h) that runs its named stages (build_stages.h): selection ->
# features -> matching -> database -> COLMAP mapping -> priors -> alignment ->
# compression -> model -> provenance.
vl_library(vl_mapping
  SOURCES frame_selection.cc alignment.cc travel.cc priors.cc model_checks.cc model_repair.cc
    build_stages.cc build_pipeline.cc
  PUBLIC_LIBS vl_model vl_sfm vl_matching vl_features vl_geo vl_geometry vl_dataset vl_base
              Eigen3::Eigen
  PRIVATE_LIBS ${OpenCV_LIBS} spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_definitions(vl_mapping PRIVATE VL_VERSION="${PROJECT_VERSION}")
