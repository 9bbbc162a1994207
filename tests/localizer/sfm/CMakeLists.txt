vl_test(sfm_test SOURCES sfm_test.cc LIBS vl_sfm SQLite::SQLite3)

vl_test(kitti_sfm_test
  SOURCES kitti_sfm_test.cc
  LIBS vl_sfm ${OpenCV_LIBS}
  LABELS slow)
