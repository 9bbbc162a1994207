vl_test(tracking_test
  SOURCES klt_tracker_test.cc
  LIBS vl_tracking opencv_core opencv_imgproc)
vl_benchmark(tracking_benchmark
  SOURCES klt_tracker_benchmark.cc
  LIBS vl_tracking opencv_core opencv_imgproc)
