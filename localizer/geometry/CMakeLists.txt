vl_library(vl_geometry
  SOURCES rigid3.cc
  PUBLIC_LIBS Eigen3::Eigen vl_base)
