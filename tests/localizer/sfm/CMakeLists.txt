vl_test(sfm_test SOURCES sfm_test.cc LIBS vl_sfm SQLite::SQLite3)
