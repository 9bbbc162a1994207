vl_test(geo_test
  SOURCES geodesy_test.cc
  LIBS vl_geo)
