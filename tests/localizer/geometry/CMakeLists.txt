vl_test(geometry_test
  SOURCES rigid3_test.cc camera_test.cc tum_test.cc trajectory_io_test.cc similarity_test.cc
  LIBS vl_geometry)
