vl_library(vl_geo
  SOURCES geo_point.cc geodesy.cc control_points.cc lat_lon_argument.cc
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS vl_base vl_geographiclib pugixml::pugixml)
