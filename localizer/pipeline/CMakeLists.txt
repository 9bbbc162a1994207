vl_library(vl_pipeline
  SOURCES localizer.cc run.cc query.cc overlay.cc
  PUBLIC_LIBS vl_tracking vl_pose vl_filter vl_features vl_model vl_dataset vl_geometry
              vl_base
  PRIVATE_LIBS spdlog::spdlog nlohmann_json::nlohmann_json opencv_core opencv_imgproc
               opencv_videoio)
