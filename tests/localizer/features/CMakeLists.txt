vl_test(features_test SOURCES sift_test.cc LIBS vl_features ${OpenCV_LIBS})
