vl_library(vl_model
  SOURCES model.cc compression.cc model_index.cc ply.cc catalogue.cc
  PUBLIC_LIBS vl_sfm vl_features vl_geo vl_geometry vl_base Eigen3::Eigen
  PRIVATE_LIBS opencv_flann opencv_core
               vl_geographiclib spdlog::spdlog)
