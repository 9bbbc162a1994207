vl_library(vl_sfm
  SOURCES reconstruction.cc colmap_database.cc colmap_commands.cc colmap_model.cc
    prior_bundle_adjustment.cc two_view_consistency.cc
  PUBLIC_LIBS Eigen3::Eigen vl_base vl_geometry vl_features vl_matching
  PRIVATE_LIBS SQLite::SQLite3 Ceres::ceres spdlog::spdlog)
