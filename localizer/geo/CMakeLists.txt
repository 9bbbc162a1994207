vl_library(vl_geo
  SOURCES geodesy.cc lat_lon_argument.cc
  PUBLIC_LIBS Eigen3::Eigen vl_base vl_dataset
  PRIVATE_LIBS vl_geographiclib pugixml::pugixml)
