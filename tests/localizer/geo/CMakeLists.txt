vl_test(geo_test
  SOURCES geodesy_test.cc control_points_test.cc
  LIBS vl_geo)
